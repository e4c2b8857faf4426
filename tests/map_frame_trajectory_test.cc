#include "estimator/relocalization/map_frame_trajectory.h"

#include <gtest/gtest.h>

namespace galio {
namespace {

Eigen::Isometry3d At(double x, double y) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << x, y, 0;
  return T;
}

TEST(MapFrameTrajectory, RevolutionsBeforeTheFindFollowTheOdometryIntoTheMap) {
  MapFrameTrajectory traj;
  // The odometry frame sits 100 m east of the map's origin.
  const Eigen::Isometry3d T_map_odom = At(100, 0);
  for (int i = 0; i < 5; ++i) {
    const Eigen::Isometry3d T_odom_imu = At(i, 0);
    std::optional<Eigen::Isometry3d> registered;
    if (i >= 3) registered = T_map_odom * T_odom_imu;
    traj.Add(0.1 * i, T_odom_imu, 0, registered);
  }
  const Trajectory poses = traj.Poses();
  ASSERT_EQ(poses.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(poses[i].T_world_body.translation().x(), 100 + i, 1e-9);
  }
  EXPECT_EQ(traj.registered(), 2u);
}

TEST(MapFrameTrajectory, ASegmentNeverRegisteredHasNoMapPose) {
  MapFrameTrajectory traj;
  traj.Add(0.0, At(0, 0), 0, At(50, 0));
  traj.Add(0.1, At(1, 0), 0, std::nullopt);
  // A recovery re-anchored the odometry: the old segment's transform does not carry over.
  traj.Add(0.2, At(7, 7), 1, std::nullopt);
  traj.Add(0.3, At(8, 7), 1, std::nullopt);
  const Trajectory poses = traj.Poses();
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_NEAR(poses[1].T_world_body.translation().x(), 51, 1e-9);
}

TEST(MapFrameTrajectory, TheNearestRegistrationInTimeAnchorsAGap) {
  MapFrameTrajectory traj;
  traj.Add(0.0, At(0, 0), 0, At(10, 0));  // T_map_odom: +10 east
  traj.Add(1.0, At(1, 0), 0, std::nullopt);
  traj.Add(2.0, At(2, 0), 0, std::nullopt);
  traj.Add(2.5, At(3, 0), 0, At(13, 1));  // the odometry drifted: +10 east, +1 north
  const Trajectory poses = traj.Poses();
  ASSERT_EQ(poses.size(), 4u);
  EXPECT_NEAR(poses[1].T_world_body.translation().y(), 0, 1e-9);  // nearer the first
  EXPECT_NEAR(poses[2].T_world_body.translation().y(), 1, 1e-9);  // nearer the last
  // A re-levelled odometry frame moves the stored odometry poses, not the map's.
  Eigen::Isometry3d shift = At(0, 5);
  traj.TransformOdometry(shift);
  const Trajectory moved = traj.Poses();
  EXPECT_NEAR(moved[1].T_world_body.translation().y(), 0, 1e-9);
}

}  // namespace
}  // namespace galio
