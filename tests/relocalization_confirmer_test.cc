// A relocalisation is taken only after several found attempts in a row agree through the
// odometry; a miss between them, or a jump, starts the count again.
#include "estimator/relocalization/relocalization_confirmer.h"

#include <gtest/gtest.h>

namespace galio {
namespace {

Eigen::Isometry3d Pose(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0);
  return T;
}

// A found attempt at odometry pose T_odom_imu of a map frame T_map_odom.
RelocalizationResult Found(const Eigen::Isometry3d& T_map_odom,
                           const Eigen::Isometry3d& T_odom_imu) {
  RelocalizationResult r;
  r.outcome = RelocalizationOutcome::kFound;
  r.T_map_imu = T_map_odom * T_odom_imu;
  return r;
}

RelocalizationResult Miss(RelocalizationOutcome o) {
  RelocalizationResult r;
  r.outcome = o;
  return r;
}

TEST(RelocalizationConfirmer, TakesThePlaceOnceThreeInARowAgree) {
  RelocalizationConfirmer c{RelocalizationConfig()};
  const Eigen::Isometry3d T_map_odom = Pose(100, -40, 2.0);
  EXPECT_FALSE(c.Add(Found(T_map_odom, Pose(0, 0, 0)), Pose(0, 0, 0)));
  EXPECT_FALSE(c.Add(Found(T_map_odom, Pose(1, 0, 0.01)), Pose(1, 0, 0.01)));
  const auto taken = c.Add(Found(T_map_odom * Pose(0.1, 0, 0), Pose(2, 0, 0.02)), Pose(2, 0, 0.02));
  ASSERT_TRUE(taken);
  EXPECT_TRUE(taken->isApprox(T_map_odom * Pose(0.1, 0, 0), 1e-9));
  EXPECT_TRUE(c.confirmed());
  // Once taken, a miss is only a miss, and an attempt that disagrees is not taken.
  EXPECT_FALSE(c.Add(Miss(RelocalizationOutcome::kAmbiguous), Pose(3, 0, 0)));
  EXPECT_FALSE(c.Add(Found(Pose(60, 0, M_PI), Pose(4, 0, 0)), Pose(4, 0, 0)));
  EXPECT_TRUE(c.Add(Found(T_map_odom, Pose(5, 0, 0)), Pose(5, 0, 0)));
}

TEST(RelocalizationConfirmer, AMissOrAJumpBetweenFindsStartsAgain) {
  RelocalizationConfirmer c{RelocalizationConfig()};
  const Eigen::Isometry3d wrong = Pose(35, -36, M_PI), right = Pose(40, -76, 0);
  // The look-alike twice, a miss, twice again, then ambiguous: never three in a row.
  EXPECT_FALSE(c.Add(Found(wrong, Pose(0, 0, 0)), Pose(0, 0, 0)));
  EXPECT_FALSE(c.Add(Found(wrong, Pose(1, 0, 0)), Pose(1, 0, 0)));
  EXPECT_FALSE(c.Add(Miss(RelocalizationOutcome::kUnverified), Pose(2, 0, 0)));
  EXPECT_FALSE(c.Add(Found(wrong, Pose(3, 0, 0)), Pose(3, 0, 0)));
  EXPECT_FALSE(c.Add(Found(wrong, Pose(4, 0, 0)), Pose(4, 0, 0)));
  // Then the right place: the look-alike's two do not count towards it.
  EXPECT_FALSE(c.Add(Found(right, Pose(5, 0, 0)), Pose(5, 0, 0)));
  EXPECT_FALSE(c.Add(Found(right, Pose(6, 0, 0)), Pose(6, 0, 0)));
  EXPECT_FALSE(c.confirmed());
  EXPECT_TRUE(c.Add(Found(right, Pose(7, 0, 0)), Pose(7, 0, 0)));
}

}  // namespace
}  // namespace galio
