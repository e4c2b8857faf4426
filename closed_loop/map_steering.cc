#include "closed_loop/map_steering.h"

namespace galio {

MapSteering::Pose MapSteering::Update(const Eigen::Isometry3d& T_odom_imu,
                                      const std::optional<Eigen::Isometry3d>& T_map_imu,
                                      const Eigen::Isometry3d& T_odom_anchor) {
  Pose p{T_odom_imu, T_odom_anchor};
  if (T_map_imu) {
    if (!anchor_in_map_) anchor_in_map_ = *T_map_imu * T_odom_imu.inverse() * T_odom_anchor;
    p = {*T_map_imu, *anchor_in_map_};
    last_in_map_ = T_map_imu;
    last_odometry_ = T_odom_imu;
  } else if (anchor_in_map_) {
    p = {*last_in_map_ * last_odometry_.inverse() * T_odom_imu, *anchor_in_map_};
  }
  return p;
}

}  // namespace galio
