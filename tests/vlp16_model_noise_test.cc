// The VLP-16 model's keyed normals: moments, tail and wedge probabilities of the ziggurat
// against the normal distribution, independence of the pair, and determinism.
#include "sensor_models/vlp16_model_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sensor_models/random.h"

namespace galio {
namespace {

// Normal CDF.
double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(Vlp16ModelNoise, MomentsAndQuantilesAreNormal) {
  const int n = 2000000;
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  // Bins chosen to cover the ziggurat's rectangles (|x| < 3.44), its wedges and its tail.
  const std::vector<double> edges = {-4.0, -3.44, -2.5, -1.5, -0.5, 0.0, 0.5, 1.5, 2.5, 3.44, 4.0};
  std::vector<int> bins(edges.size() + 1, 0);
  for (int i = 0; i < n; ++i) {
    const double x = ZigguratNormal(HashCombine(77, static_cast<uint64_t>(i)));
    s1 += x, s2 += x * x, s3 += x * x * x, s4 += x * x * x * x;
    size_t b = 0;
    while (b < edges.size() && x >= edges[b]) ++b;
    ++bins[b];
  }
  // Standard errors of the sample moments: sqrt(1/n), sqrt(2/n), sqrt(15/n), sqrt(96/n).
  EXPECT_NEAR(s1 / n, 0.0, 5 * std::sqrt(1.0 / n));
  EXPECT_NEAR(s2 / n, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s3 / n, 0.0, 5 * std::sqrt(15.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5 * std::sqrt(96.0 / n));
  // Every bin's count within 5 binomial sigma of the normal probability.
  for (size_t b = 0; b < bins.size(); ++b) {
    const double lo = b == 0 ? 0.0 : Phi(edges[b - 1]);
    const double hi = b == edges.size() ? 1.0 : Phi(edges[b]);
    const double p = hi - lo;
    EXPECT_NEAR(bins[b], n * p, 5 * std::sqrt(n * p * (1 - p)) + 1) << "bin " << b;
  }
}

TEST(Vlp16ModelNoise, PairIsUncorrelatedAndKeyed) {
  const int n = 400000;
  double sab = 0, sa = 0, sb = 0;
  for (int i = 0; i < n; ++i) {
    const NormalPair p = HashNormalPair(HashCombine(5, static_cast<uint64_t>(i)));
    sab += p.a * p.b, sa += p.a, sb += p.b;
  }
  EXPECT_NEAR(sab / n - (sa / n) * (sb / n), 0.0, 5 / std::sqrt(n));
  // Same key, same values; neighbouring keys, other values.
  const NormalPair x = HashNormalPair(12345), y = HashNormalPair(12345), z = HashNormalPair(12346);
  EXPECT_EQ(x.a, y.a);
  EXPECT_EQ(x.b, y.b);
  EXPECT_NE(x.a, z.a);
  EXPECT_NE(x.a, x.b);
}

}  // namespace
}  // namespace galio
