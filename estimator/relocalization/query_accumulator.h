// A relocalisation query of more than one revolution: the last `revolutions` revolutions'
// features carried by the odometry into the newest one's IMU frame. Over a second of driving
// the odometry is good to millimetres, and the query sees the street behind the vehicle as
// well as around it: a stretch that looks like another from one place (the same street seen
// the other way round) rarely does with what came before it.
//
//   QueryAccumulator acc(config.relocalization.query_revolutions);
//   acc.Add(features_imu, T_odom_imu);
//   relocalizer.Relocalize(acc.Query(), T_odom_imu.rotation());
#pragma once

#include <Eigen/Geometry>
#include <deque>

#include "estimator/mapping/feature_cloud.h"

namespace galio {

class QueryAccumulator {
 public:
  explicit QueryAccumulator(int revolutions) : revolutions_(revolutions < 1 ? 1 : revolutions) {}

  void Add(const FeatureCloud& features_imu, const Eigen::Isometry3d& T_odom_imu);
  // The odometry frame changed (x_new = T_new_old x_old), or was re-anchored (Clear()).
  void TransformOdometry(const Eigen::Isometry3d& T_new_old);
  void Clear() { held_.clear(); }
  // The held revolutions' features in the newest one's IMU frame (empty before any Add).
  FeatureCloud Query() const;

 private:
  struct Held {
    FeatureCloud features_imu;
    Eigen::Isometry3d T_odom_imu;
  };
  int revolutions_;
  std::deque<Held> held_;
};

}  // namespace galio
