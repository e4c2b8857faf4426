// Keeping the odometry frame level while driving. The sliding window estimates the direction
// of gravity in the frame (window.estimate_gravity); once it has moved from -z by more than
// min_tilt_deg, the estimator turns the whole estimate (map, window, states) about the current
// position so that gravity points down -z again, and earlier outputs move with it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace galio {

struct ReLevelConfig {
  // Not smaller: below this a re-level mostly turns noise, re-hashes the map for nothing, and
  // makes two runs of nearly the same input differ by when the frame turned.
  double min_tilt_deg = 0.2;    // re-level once gravity is this far from -z [deg]
  double min_interval_s = 2.0;  // and at most this often (each turn re-hashes the map) [s]

  template <class V>
  void VisitParams(V& v) {
    v.Double("min_tilt_deg", &min_tilt_deg, "deg", 0, 10,
             "re-level the frame once gravity's estimate is this far from -z");
    v.Double("min_interval_s", &min_interval_s, "s", 0, 1e4, "time between re-levellings");
  }
};

// The rotation that takes g = Exp([ax, ay, 0]) (0, 0, -|g|) back to -z: Exp(-[ax, ay, 0]).
Eigen::Matrix3d ReLevelRotation(const Eigen::Vector2d& tilt);

}  // namespace galio
