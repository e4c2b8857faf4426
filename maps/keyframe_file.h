// The binary keyframe file of a saved map (keyframes.gN.bin, docs/formats.md "A saved map"):
// the keyframes with their poses and features and the pose graph's edges, little-endian, with
// an FNV-1a checksum of everything before it.
#pragma once

#include <string>

#include "estimator/mapping/session_map.h"

namespace galio {

// 2: fixes.csv gained the antenna's position in the map frame (map_x, map_y, map_z).
inline constexpr int kMapFormatVersion = 2;

// The file's bytes for map's keyframes and edges.
std::string MapKeyframesBytes(const SessionMap& map);

// The keyframes and edges of one file's bytes (into map->keyframes and map->edges); `name`
// names it in errors. Throws InputError naming the problem: bad magic or version, a checksum
// that does not match, counts beyond the size, a non-finite or non-rigid pose, a bad sigma.
void ParseMapKeyframes(const std::string& bytes, const std::string& name, SessionMap* map);

}  // namespace galio
