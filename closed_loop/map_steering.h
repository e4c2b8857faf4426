// The controller's pose in a drive localised in a saved map (`galio drive --map`).
//
// Until the car is found in the map it steers on the odometry. At the find, the route's
// anchor (where the car stood when it set off, as the odometry holds it) is put in the map
// once, through the odometry then, so the pose is continuous there; from then on the map's
// corrections of the odometry reach the car. When tracking is lost again the car
// dead-reckons from its last map pose with the odometry.
//
// With a taught route (taught_route.h), the anchor found in the map is refined at the find by
// laying the route onto the map's keyframe path, and every pose handed out is moved by the
// taught path's offset from the route there (teach and repeat).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "closed_loop/taught_route.h"
#include "estimator/mapping/session_map.h"
#include "sim/path_follower.h"

namespace galio {

// Teach and repeat's inputs: the path the follower drives, path_length_m of it, taken into the
// route frame (T_world_route: where the car started, levelled), and the map's keyframe path as
// the rear axle (rear_axle_body, the point the follower steers) of each keyframe in the map's
// ENU, the frame of the pose the run hands out.
TaughtRoute TaughtRouteOnMap(const ReferencePath& path, double path_length_m,
                             const Eigen::Isometry3d& T_world_route,
                             const Eigen::Vector3d& rear_axle_body, const SessionMap& map);

class MapSteering {
 public:
  struct Pose {
    Eigen::Isometry3d T_out;     // the car's pose as published
    Eigen::Isometry3d T_anchor;  // the route's anchor in the same frame
  };

  // One revolution: its odometry pose, the pose in the map's ENU when tracking, and the
  // route's anchor as the odometry holds it now.
  Pose Update(const Eigen::Isometry3d& T_odom_imu,
              const std::optional<Eigen::Isometry3d>& T_map_imu,
              const Eigen::Isometry3d& T_odom_anchor);
  // Before the find: the route and the map's path to lay it onto.
  void SetTaughtRoute(TaughtRoute taught) { taught_ = std::move(taught); }
  // The fit was accepted at the find.
  bool taught() const { return taught_ && taught_->fitted(); }
  // One line on the fit (its RMS, and that of the start found), for the drive's log.
  std::string TaughtSummary() const;
  // The odometry frame changed (re-levelled: x_new = T_new_old x_old).
  void TransformOdometry(const Eigen::Isometry3d& T_new_old) {
    last_odometry_ = T_new_old * last_odometry_;
  }

 private:
  // The pose handed out: T_out moved by the taught path's offset in the route frame.
  Eigen::Isometry3d Repeated(const Eigen::Isometry3d& T_out) const;

  std::optional<TaughtRoute> taught_;
  std::optional<Eigen::Isometry3d> anchor_in_map_, last_in_map_;
  Eigen::Isometry3d last_odometry_ = Eigen::Isometry3d::Identity();  // at last_in_map_
};

}  // namespace galio
