// `galio map merge A B --out C`: two maps built separately become one, in A's frame.
//
// 1. A first guess of where B's map frame sits in A's: through their georeferences (B's
//    map -> B's ENU -> ECEF -> A's ENU -> A's map), exact up to the two receivers' offsets
//    (metres); without a georeference on both, none.
// 2. Every merge_every-th keyframe of B is relocalised in A (relocalizer.h, around the guess
//    when there is one): each place found gives T_A_B = T_A_imu T_B_imu^-1. The largest set of
//    them that agree (agree_m, agree_deg) decides, if it has at least min_agreeing; its mean
//    is T_A_B, and those keyframes count as registered in A.
// 3. B, moved by T_A_B (its keyframes, fixes, dense map; its fixes' ENU into A's), is added to A
//    as a session is (map_extension.h): keyframes of places A lacks, inter-session edges,
//    B's sessions, the georeference from every session's fixes.
// Maps that do not overlap are merged by their georeferences alone, with a warning; without
// them, not at all (an error).
#pragma once

#include <CLI/CLI.hpp>

namespace galio {

void AddMapMergeCommand(CLI::App* map_command);

}  // namespace galio
