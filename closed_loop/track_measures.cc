#include "closed_loop/track_measures.h"

#include <algorithm>
#include <cmath>

namespace galio {

TrackMeasures::TrackMeasures(const ReferencePath& path, const VehicleGeometry& geometry)
    : path_(path), rear_axle_body_(geometry.rear_axle_body) {}

double TrackMeasures::Add(const Eigen::Isometry3d& T_world_body) {
  const Eigen::Vector2d rear = (T_world_body * rear_axle_body_).head<2>();
  // Near the previous projection, as the follower searches: a route that passes a place twice
  // must not jump to the other pass.
  const double s = path_.Project(rear, s_ - 2.0, s_ + 5.0);
  // Across the path only: before the path's start (the rear axle of a car standing at the
  // route's first waypoint) the distance along it is not an error.
  const ReferencePath::Sample at = path_.At(s);
  const Eigen::Vector2d normal(-std::sin(at.heading), std::cos(at.heading));
  const double error = std::abs((rear - at.p).dot(normal));
  s_ = std::max(s_, s);
  sum_m_ += error;
  max_m_ = std::max(max_m_, error);
  ++samples_;
  return error;
}

}  // namespace galio
