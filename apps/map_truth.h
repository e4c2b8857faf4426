// Simulated data only: a saved map's frame against the simulator's world, so that a run in
// the map can be judged against the truth in the map's own frame (`galio evaluate --in-map`,
// `galio map locate --check-truth`).
//
// The map's keyframes of every session whose dataset (as map.yaml names it) has its
// ground_truth.tum are associated with that truth by time, and one rigid transform (SE(3), no
// scale) fits them all: what is left over is the map's own error.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "estimator/mapping/session_map.h"

namespace galio {

struct MapTruthAlignment {
  Eigen::Isometry3d T_map_world = Eigen::Isometry3d::Identity();
  int keyframes = 0;  // associated with the truth
  int sessions = 0;   // whose truth was found
  double rms_m = 0;   // of the keyframes' positions after alignment [m]
};

// Throws InputError when no session's truth can be read or too few keyframes overlap it.
MapTruthAlignment AlignMapToTruth(const SessionMap& map);

// The map's absolute error, for `galio map info --check-truth`: each keyframe in ENU
// (T_enu_map T_map_imu) against its session's truth at its time, per session and in all
// (the simulator's world frame is the ENU of the scene's origin, the map's origin when the
// sessions' datasets declared it), and the map's shape error (AlignMapToTruth's RMS).
// Text lines; throws InputError as AlignMapToTruth does.
std::string MapTruthText(const SessionMap& map);

}  // namespace galio
