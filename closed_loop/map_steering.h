// The controller's pose in a drive localised in a saved map (`galio drive --map`).
//
// Until the car is found in the map it steers on the odometry. At the find, the route's
// anchor (where the car stood when it set off, as the odometry holds it) is put in the map
// once, through the odometry then, so the pose is continuous there; from then on the map's
// corrections of the odometry reach the car. When tracking is lost again the car
// dead-reckons from its last map pose with the odometry.
#pragma once

#include <Eigen/Geometry>
#include <optional>

namespace galio {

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
  // The odometry frame changed (re-levelled: x_new = T_new_old x_old).
  void TransformOdometry(const Eigen::Isometry3d& T_new_old) {
    last_odometry_ = T_new_old * last_odometry_;
  }

 private:
  std::optional<Eigen::Isometry3d> anchor_in_map_, last_in_map_;
  Eigen::Isometry3d last_odometry_ = Eigen::Isometry3d::Identity();  // at last_in_map_
};

}  // namespace galio
