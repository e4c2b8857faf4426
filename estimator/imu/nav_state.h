// The navigation state of the IMU body at one instant.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace galio {

struct NavState {
  double t = 0.0;                                                 // [s]
  Eigen::Isometry3d T_world_imu = Eigen::Isometry3d::Identity();  // pose of the IMU
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();              // [m/s] IMU velocity
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();            // [rad/s]
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();           // [m/s^2]
};

}  // namespace galio
