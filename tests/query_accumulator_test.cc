#include "estimator/relocalization/query_accumulator.h"

#include <gtest/gtest.h>

namespace galio {
namespace {

Eigen::Isometry3d At(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = x;
  return T;
}

FeatureCloud OnePoint(double x) {
  FeatureCloud f;
  f.surfaces.emplace_back(x, 0, 0);
  f.edges.emplace_back(x, 1, 0);
  return f;
}

TEST(QueryAccumulator, CarriesTheLastRevolutionsIntoTheNewestFrame) {
  QueryAccumulator acc(3);
  EXPECT_EQ(acc.Query().size(), 0u);
  // A wall at x = 10 in the odometry frame seen from x = 0, 1, 2, 3.
  for (int k = 0; k < 4; ++k) acc.Add(OnePoint(10.0 - k), At(k));
  const FeatureCloud q = acc.Query();
  // Three held (the first dropped), at most twice the newest's points a class: 2 of 3.
  ASSERT_EQ(q.surfaces.size(), 2u);
  for (const Eigen::Vector3d& p : q.surfaces) EXPECT_NEAR(p.x(), 7.0, 1e-12);  // from x = 3
  // A frame change moves every held pose alike: the query does not change.
  acc.TransformOdometry(At(5));
  const FeatureCloud moved = acc.Query();
  for (const Eigen::Vector3d& p : moved.surfaces) EXPECT_NEAR(p.x(), 7.0, 1e-12);
  acc.Clear();
  EXPECT_EQ(acc.Query().size(), 0u);
}

TEST(QueryAccumulator, OneRevolutionIsTheRevolution) {
  QueryAccumulator acc(1);
  acc.Add(OnePoint(4), At(9));
  const FeatureCloud q = acc.Query();
  ASSERT_EQ(q.surfaces.size(), 1u);
  EXPECT_EQ(q.surfaces[0].x(), 4);
}

}  // namespace
}  // namespace galio
