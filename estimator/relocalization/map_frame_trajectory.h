// A drive's poses in a saved map's frame, for the final trajectory of a run localised in it.
//
// Online, a revolution has a map pose only once the vehicle was found. Afterwards every
// revolution can be put there: the odometry is precise over a few hundred metres, so a
// revolution without its own map registration takes the odometry-to-map transform of the
// registered revolution nearest in time, as long as no re-anchoring of the odometry (a
// recovery: another segment) lies between them. A segment never registered has no map pose.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "common/stamped_pose.h"

namespace galio {

class MapFrameTrajectory {
 public:
  // One revolution in time order: its odometry pose, the odometry's segment (a new one after
  // each recovery) and its registered map pose when it has one.
  void Add(double t, const Eigen::Isometry3d& T_odom_imu, int segment,
           const std::optional<Eigen::Isometry3d>& T_map_imu_registered);
  // The odometry frame changed (re-levelled: x_new = T_new_old x_old).
  void TransformOdometry(const Eigen::Isometry3d& T_new_old);
  // Every revolution that can be put in the map, in time order.
  Trajectory Poses() const;
  size_t registered() const;

 private:
  struct Revolution {
    double t;
    Eigen::Isometry3d T_odom_imu;
    int segment;
    std::optional<Eigen::Isometry3d> T_map_imu;
  };
  std::vector<Revolution> revolutions_;
};

}  // namespace galio
