// TraverseVoxels (Amanatides-Woo 3D DDA) against dense sampling of the segment: it must visit
// every voxel the segment passes, in order, each once, and nothing the segment does not touch.
#include "estimator/mapping/voxel_traversal.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>
#include <vector>

namespace galio {
namespace {

using Key = std::tuple<int, int, int>;
Key KeyOf(const Eigen::Vector3i& v) { return {v.x(), v.y(), v.z()}; }

Eigen::Vector3i VoxelOf(const Eigen::Vector3d& p, double inv) {
  return (p * inv).array().floor().cast<int>().matrix();
}

// Distance from the segment a-b to the voxel ijk (a box), in voxels, by sampling the segment.
double SegmentToVoxel(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double inv,
                      const Eigen::Vector3i& ijk) {
  const Eigen::Vector3d lo = ijk.cast<double>(), hi = lo + Eigen::Vector3d::Ones();
  double best = 1e9;
  for (int k = 0; k <= 20000; ++k) {
    const Eigen::Vector3d p = (a + (b - a) * (k / 20000.0)) * inv;
    best = std::min(best, (p - p.cwiseMax(lo).cwiseMin(hi)).norm());
  }
  return best;
}

TEST(VoxelTraversal, VisitsExactlyTheVoxelsTheSegmentCrosses) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const double voxel = 0.3, inv = 1.0 / voxel;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng));
    Eigen::Vector3d b(u(rng), u(rng), u(rng));
    if (trial % 10 == 0) b.z() = a.z();  // axis-parallel components
    if (trial % 20 == 0) b.y() = a.y();
    std::vector<Eigen::Vector3i> visited;
    TraverseVoxels(a, b, inv, [&](const Eigen::Vector3i& ijk) { visited.push_back(ijk); });
    ASSERT_FALSE(visited.empty());
    EXPECT_EQ(visited.front(), VoxelOf(a, inv));
    EXPECT_EQ(visited.back(), VoxelOf(b, inv));
    std::set<Key> unique;
    for (size_t i = 0; i < visited.size(); ++i) {
      EXPECT_TRUE(unique.insert(KeyOf(visited[i])).second) << "voxel visited twice";
      // Consecutive voxels share a face.
      if (i > 0) {
        EXPECT_EQ((visited[i] - visited[i - 1]).cwiseAbs().sum(), 1);
      }
      // Every visited voxel touches the segment.
      EXPECT_LT(SegmentToVoxel(a, b, inv, visited[i]), 2e-3) << "trial " << trial;
    }
    // Every voxel a dense sample of the segment lands in was visited.
    for (int k = 0; k <= 5000; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (k / 5000.0);
      EXPECT_TRUE(unique.count(KeyOf(VoxelOf(p, inv)))) << "trial " << trial << " sample " << k;
    }
  }
}

TEST(VoxelTraversal, ZeroLengthSegmentVisitsItsVoxel) {
  std::vector<Eigen::Vector3i> visited;
  const Eigen::Vector3d p(1.05, -2.25, 0.45);
  TraverseVoxels(p, p, 10.0, [&](const Eigen::Vector3i& ijk) { visited.push_back(ijk); });
  ASSERT_EQ(visited.size(), 1u);
  EXPECT_EQ(visited[0], Eigen::Vector3i(10, -23, 4));
}

}  // namespace
}  // namespace galio
