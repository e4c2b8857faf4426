// Narrow objects (estimator/frontend/narrow_objects.h) on simulated VLP-16 scans of an open
// quay: a road, a 0.4 m mast and a 1.5 m crane leg standing against the sky, a 10 m long shed,
// and a 0.4 m block floating where only one ring crosses it. The mast and the leg must give
// pole returns on their vertical axes from several rings; nothing else may.
#include "estimator/frontend/narrow_objects.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "estimator/frontend/feature_extraction.h"
#include "sensor_models/vlp16_model.h"
#include "tests/test_worlds.h"

namespace galio {
namespace {

constexpr double kSensorHeightM = 1.8;
const Eigen::Vector2d kMast(25, 5), kLeg(-36, 2), kBlock(20, -8);  // the leg seen face-on

test_worlds::AnalyticWorld Quay() {
  test_worlds::AnalyticWorld w;
  w.AddPlane({0, 0, 1}, 0, Material::kAsphalt);
  w.AddBox({kMast.x() - 0.2, kMast.y() - 0.2, 0}, {kMast.x() + 0.2, kMast.y() + 0.2, 12},
           Material::kMetal);
  w.AddBox({kLeg.x() - 0.75, kLeg.y() - 0.75, 0}, {kLeg.x() + 0.75, kLeg.y() + 0.75, 40},
           Material::kMetal);
  w.AddBox({-5, 18, 0}, {5, 24, 6}, Material::kConcrete);  // the shed: 10 m, 20 m away
  // Ring 9 (+1 deg) meets it at 2.15 m; the rings beside it pass 0.7 m above and below.
  w.AddBox({kBlock.x() - 0.2, kBlock.y() - 0.2, 1.95}, {kBlock.x() + 0.2, kBlock.y() + 0.2, 2.35},
           Material::kConcrete);
  return w;
}

LidarScan StaticScan(const test_worlds::AnalyticWorld& world, uint64_t seed) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = kSensorHeightM;
  return Vlp16Model(Vlp16Config(), seed)
      .Scan(
          0, 0.0, [T](double) { return T; }, world, 2);
}

double HorizontalDistance(const FeaturePoint& f, const Eigen::Vector2d& axis) {
  return (f.p.head<2>().cast<double>() - axis).norm();
}

ScanFeatures Features(const LidarScan& scan, double narrow_max_width_m) {
  FeatureExtractionConfig config;
  config.selection.narrow_max_width_m = narrow_max_width_m;
  return FeatureExtractor(config).Extract(scan);
}

TEST(NarrowObjects, MastAndCraneLegGiveEdgesOnTheirAxesFromSeveralRings) {
  const LidarScan scan = StaticScan(Quay(), 3);
  const ScanFeatures with = Features(scan, FeatureSelectionConfig().narrow_max_width_m);
  for (const auto& [axis, half_width] : {std::pair{kMast, 0.2}, std::pair{kLeg, 0.75}}) {
    std::set<int> rings;
    for (const FeaturePoint& f : with.poles) {
      // On the object's near face, within its half width of the axis (plus range noise).
      if (HorizontalDistance(f, axis) < half_width * std::sqrt(2.0) + 0.05) rings.insert(f.ring);
    }
    EXPECT_GE(rings.size(), 5u) << "object at " << axis.transpose();
  }
  for (const FeaturePoint& f : with.poles) {
    EXPECT_TRUE(HorizontalDistance(f, kMast) < 0.4 || HorizontalDistance(f, kLeg) < 1.1)
        << "pole return at " << f.p.transpose();
  }
  // LOAM's selection gives the mast nothing (the leg, 12 columns wide, at most its nearest
  // corner), and a zero width turns the narrow objects off.
  for (const FeaturePoint& f : with.edges) EXPECT_GT(HorizontalDistance(f, kMast), 1.0);
  EXPECT_TRUE(Features(scan, 0).poles.empty());
}

TEST(NarrowObjects, WideObjectsAndOneRingGlimpsesAddNothing) {
  const LidarScan scan = StaticScan(Quay(), 4);
  const ScanFeatures with = Features(scan, FeatureSelectionConfig().narrow_max_width_m);
  const ScanFeatures without = Features(scan, 0);
  const auto points = [](const std::vector<FeaturePoint>& features) {
    std::vector<Eigen::Vector3f> out;
    for (const FeaturePoint& f : features) out.push_back(f.p);
    return out;
  };
  // LOAM's edges are untouched, the shed's corners among them.
  EXPECT_FALSE(without.edges.empty());
  EXPECT_EQ(points(with.edges), points(without.edges));
  // The shed (wider than narrow_max_width_m) and the block (one ring) give no pole returns.
  for (const FeaturePoint& f : with.poles) {
    EXPECT_GT((f.p.head<2>() - Eigen::Vector2f(0, 21)).norm(), 8.0) << "on the shed";
    EXPECT_GT(HorizontalDistance(f, kBlock), 0.5);
  }
  EXPECT_FALSE(with.poles.empty());
  EXPECT_EQ(with.surfaces.size(), without.surfaces.size());
  EXPECT_EQ(with.ground.size(), without.ground.size());
}

TEST(NarrowObjects, PartlyHiddenRunsAreNotObjects) {
  // A mast right behind a wider box, seen past its left side: the run the ring sees of it is
  // bounded on one side by the nearer box, so its middle is not the mast's axis.
  test_worlds::AnalyticWorld w;
  w.AddPlane({0, 0, 1}, 0, Material::kAsphalt);
  w.AddBox({9.5, -2.0, 0}, {10.5, 0.1, 8}, Material::kConcrete);  // 10 m ahead, to the right
  w.AddBox({29.8, 0.0, 0}, {30.2, 0.4, 12}, Material::kMetal);    // the mast, mostly hidden
  const ScanFeatures f = Features(StaticScan(w, 5), FeatureSelectionConfig().narrow_max_width_m);
  for (const FeaturePoint& e : f.poles) {
    EXPECT_FALSE(e.p.x() > 29 && e.p.x() < 31)
        << "pole return on the hidden mast at " << e.p.transpose();
  }
}

}  // namespace
}  // namespace galio
