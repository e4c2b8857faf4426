// The relocaliser on exact synthetic features (tests/synthetic_features.h): a candidate's
// submap is made of the keyframes around it, whatever their order in the map, and around a
// GPS prior a look-alike place far from the fix is no rival.
#include "estimator/relocalization/relocalizer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <vector>

#include "tests/synthetic_features.h"

namespace galio {
namespace {

using test_features::ClassifyConfig;
using test_features::FeatureScene;
using test_features::Pose;

ClassifyConfig Features() {
  ClassifyConfig c;
  c.surface_stride = 4;
  c.ground_stride = 8;
  return c;
}

// Keyframes every 2 m along y = 0 from x0 to x1 (heading +x, the sensor 1.8 m up), appended
// to `map`.
void Drive(const FeatureScene& scene, double x0, double x1, std::vector<MapKeyframe>* map) {
  const Vlp16Config lidar;
  for (double x = x0; x <= x1 + 1e-9; x += 2.0) {
    MapKeyframe k;
    k.id = static_cast<int>(map->size());
    k.session = 1;
    k.t = static_cast<double>(map->size());
    k.T_map_imu = Pose({x, 0, 1.8}, 0);
    k.features_imu = scene.Scan(k.T_map_imu, k.id, lidar, Features());
    map->push_back(std::move(k));
  }
}

double Distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

// A street of buildings of random sizes, x from -70 to 70.
FeatureScene Street() { return test_features::BuildingStreet(5); }

// The map's first keyframes are of a closed route's start; its last ones, of the way back to
// it. Found at the start, the submap must hold both (by index it held only the first).
TEST(Relocalizer, TheSubmapAtAClosedRoutesStartHoldsItsEndToo) {
  const FeatureScene scene = Street();
  std::vector<MapKeyframe> map;
  Drive(scene, 0, 40, &map);    // the route's start: indices 0-20
  Drive(scene, -40, -2, &map);  // its end, coming back to the start: indices 21-40
  const Eigen::Isometry3d truth = Pose({0.4, 0.3, 1.8}, 4);
  const FeatureCloud query = scene.Scan(truth, 1000, Vlp16Config(), Features());
  RelocalizationConfig config;
  const RelocalizationResult r =
      Relocalizer(map, config).Relocalize(query, truth.rotation(), Eigen::Vector2d(1.5, 0.5));
  ASSERT_EQ(r.outcome, RelocalizationOutcome::kFound);
  std::printf("found %.3f m off, %.3f matched\n", Distance(r.T_map_imu, truth), r.match_fraction);
  EXPECT_LT(Distance(r.T_map_imu, truth), 0.1);
  // The submap by index, as it was: only the keyframes ahead of the start (a map of the
  // first pass alone gives the same submap) explains less, half of what is seen lying behind.
  std::vector<MapKeyframe> ahead(map.begin(), map.begin() + 21);
  const RelocalizationResult alone =
      Relocalizer(ahead, config).Relocalize(query, truth.rotation(), Eigen::Vector2d(1.5, 0.5));
  std::printf("with the keyframes ahead only: %s, %.3f matched\n",
              RelocalizationOutcomeName(alone.outcome), alone.match_fraction);
  // Exact data: 0.975 against 0.948 (on the harbor's noisy quay 0.73 against 0.65).
  EXPECT_GT(r.match_fraction, alone.match_fraction + 0.02);
}

// Identical stacks every 12 m along a quay: the place 12 m on looks the same.
FeatureScene Quay() {
  FeatureScene s;
  s.AddGround(0.0);
  for (double x = -72; x < 72; x += 12) {
    s.AddBox({x, 6, 0}, {x + 6, 9, 5});
    s.AddBox({x + 3, -10, 0}, {x + 5, -8, 8});
  }
  return s;
}

TEST(Relocalizer, AroundAPriorALookAlikeFarFromTheFixIsNoRival) {
  const FeatureScene scene = Quay();
  std::vector<MapKeyframe> map;
  Drive(scene, -30, 30, &map);
  const Eigen::Isometry3d truth = Pose({1.0, 0.2, 1.8}, 0);
  const FeatureCloud query = scene.Scan(truth, 1000, Vlp16Config(), Features());
  // 1 m off: the look-alikes 12 m either side are then 11 and 13 m from it, beyond the best
  // place's 1 m by more than the margin (8 m). A prior the period's third off could not tell.
  const Eigen::Vector2d fix(2.0, -0.2);
  RelocalizationConfig config;
  config.candidates = 12;
  const RelocalizationResult r = Relocalizer(map, config).Relocalize(query, truth.rotation(), fix);
  std::printf("with the margin: %s, %zu places\n", RelocalizationOutcomeName(r.outcome),
              r.places.size());
  for (const RelocalizationResult::Place& p : r.places) {
    std::printf("  at x %.2f: %.3f matched\n", p.T_map_imu.translation().x(), p.match_fraction);
  }
  ASSERT_EQ(r.outcome, RelocalizationOutcome::kFound);
  EXPECT_LT(Distance(r.T_map_imu, truth), 0.1);
  // Every look-alike a rival, the answer is ambiguous.
  config.prior_rival_margin_m = 1e5;
  const RelocalizationResult all =
      Relocalizer(map, config).Relocalize(query, truth.rotation(), fix);
  EXPECT_EQ(all.outcome, RelocalizationOutcome::kAmbiguous);
}

}  // namespace
}  // namespace galio
