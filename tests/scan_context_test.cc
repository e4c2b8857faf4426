// Scan Context: the descriptor of a place seen with another heading is the same up to a
// circular shift of its columns, and the shift is the heading difference; other places differ.
#include "estimator/relocalization/scan_context.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace galio {
namespace {

// Walls and poles around the origin, in a world frame.
std::vector<Eigen::Vector3d> Place(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-40, 40), h(0, 6);
  std::vector<Eigen::Vector3d> points;
  for (int wall = 0; wall < 12; ++wall) {
    const Eigen::Vector2d a(u(rng), u(rng)), b(u(rng), u(rng));
    const double height = h(rng) + 2;
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector2d p = a + (b - a) * (i / 199.0);
      points.emplace_back(p.x(), p.y(), -1.8 + height * (i % 7) / 6.0);
    }
  }
  return points;
}

FeatureCloud SeenWithHeading(const std::vector<Eigen::Vector3d>& world, double yaw,
                             const Eigen::Matrix3d& R_tilt) {
  // The IMU at the origin with heading yaw and some roll and pitch: points in its frame.
  const Eigen::Matrix3d R_world_imu =
      Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_tilt;
  FeatureCloud f;
  for (const Eigen::Vector3d& p : world) f.surfaces.push_back(R_world_imu.transpose() * p);
  return f;
}

TEST(ScanContext, AnotherHeadingIsAColumnShiftOfThatManySectors) {
  const ScanContextConfig c;
  const std::vector<Eigen::Vector3d> world = Place(1);
  const Eigen::Matrix3d tilt = (Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(-0.02, Eigen::Vector3d::UnitY()))
                                   .toRotationMatrix();
  const double sector = 2 * M_PI / c.sectors;
  // Half a sector off the grid, so that no point sits on a bin edge in one view only.
  const double yaw_a = 0.5 * sector + 7 * sector, yaw_b = 0.5 * sector + 2 * sector;
  const FeatureCloud a = SeenWithHeading(world, yaw_a, tilt),
                     b = SeenWithHeading(world, yaw_b, tilt);
  const Eigen::Matrix3d R_a =
      Eigen::AngleAxisd(yaw_a, Eigen::Vector3d::UnitZ()).toRotationMatrix() * tilt;
  const Eigen::Matrix3d R_b =
      Eigen::AngleAxisd(yaw_b, Eigen::Vector3d::UnitZ()).toRotationMatrix() * tilt;
  const ScanContext da = DescribePlace(a, Levelled(R_a), c),
                    db = DescribePlace(b, Levelled(R_b), c);
  const auto [distance, k] = PlaceDistance(da, db);
  EXPECT_LT(distance, 0.02);
  // a's heading is b's plus k sectors.
  EXPECT_EQ(k, 5);
  EXPECT_NEAR(Heading(R_a), Heading(R_b) + k * sector, 1e-9);
}

TEST(ScanContext, OtherPlacesAreFar) {
  const ScanContextConfig c;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const ScanContext a = DescribePlace(SeenWithHeading(Place(1), 0, I), I, c);
  const ScanContext b = DescribePlace(SeenWithHeading(Place(2), 0, I), I, c);
  EXPECT_GT(PlaceDistance(a, b).first, 0.3);
  EXPECT_LT(PlaceDistance(a, a).first, 1e-6);
  EXPECT_EQ(PlaceDistance(a, ScanContext::Zero(c.rings, c.sectors)).first, 1.0);
}

TEST(ScanContext, LevellingRemovesRollAndPitchAndKeepsTheHeading) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(-0.05, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Matrix3d L = Levelled(R);
  EXPECT_NEAR(Heading(L), 0, 1e-12);
  // Only the heading was taken off: gravity's direction in the IMU frame is unchanged.
  EXPECT_TRUE((L.transpose() * Eigen::Vector3d::UnitZ())
                  .isApprox(R.transpose() * Eigen::Vector3d::UnitZ()));
}

}  // namespace
}  // namespace galio
