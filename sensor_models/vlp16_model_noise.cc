#include "sensor_models/vlp16_model_noise.h"

#include <cmath>

#include "sensor_models/random.h"

namespace galio {
namespace {

constexpr int kLayers = 128;
constexpr double kTailStart = 3.442619855899;          // r: where the base layer's tail begins
constexpr double kLayerArea = 9.91256303526217e-3;     // area of every layer (base: with the tail)
constexpr uint64_t kGolden = 0x9e3779b97f4a7c15ULL;    // counter step between hashes of one key
constexpr uint64_t kSlowPath = 0x2545f4914f6cdd1dULL;  // salt of the bits for rejected draws
constexpr uint64_t kSecond = 0xd1b54a32d192ed03ULL;    // salt of the second normal of a pair

double Density(double x) { return std::exp(-0.5 * x * x); }

// x[i]: right edge of layer i (x[0]: width of a rectangle with the base layer's area, so that
// one uniform position serves both its rectangle and its tail); ratio[i] = x[i + 1] / x[i]:
// positions within that fraction of layer i lie under the density whatever the height.
struct Layers {
  double x[kLayers + 1];
  double ratio[kLayers];
};

Layers BuildLayers() {
  Layers l;
  l.x[0] = kLayerArea / Density(kTailStart);
  l.x[1] = kTailStart;
  // Layer i spans heights f(x[i]) .. f(x[i + 1]) with area x[i] (f(x[i + 1]) - f(x[i])) = V.
  for (int i = 2; i < kLayers; ++i) {
    l.x[i] = std::sqrt(-2.0 * std::log(kLayerArea / l.x[i - 1] + Density(l.x[i - 1])));
  }
  l.x[kLayers] = 0.0;
  for (int i = 0; i < kLayers; ++i) l.ratio[i] = l.x[i + 1] / l.x[i];
  return l;
}

const Layers kLayersTable = BuildLayers();

// Uniform in (0, 1) from the top 53 bits.
double Unit(uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

// Beyond r: x = r + e / r with e ~ Exponential(1), accepted with probability exp(-e^2 / 2r^2)
// (Marsaglia 1964), which leaves x distributed as the normal tail.
double Tail(uint64_t seed, bool negative) {
  for (uint64_t n = 0;; n += 2) {
    const double x = -std::log(Unit(Mix64(seed + n * kGolden))) / kTailStart;
    const double y = -std::log(Unit(Mix64(seed + (n + 1) * kGolden)));
    if (2.0 * y > x * x) return negative ? -(kTailStart + x) : kTailStart + x;
  }
}

}  // namespace

double ZigguratNormal(uint64_t key) {
  const Layers& l = kLayersTable;
  for (uint64_t attempt = 0;; ++attempt) {
    const uint64_t bits = Mix64(key + attempt * kGolden);
    const int i = static_cast<int>(bits & (kLayers - 1));  // the layer: the low 7 bits
    const double u = 2.0 * Unit(bits) - 1.0;               // sign and position: the top 53
    if (std::abs(u) < l.ratio[i]) return u * l.x[i];
    const uint64_t more = Mix64(bits ^ kSlowPath);
    if (i == 0) return Tail(more, u < 0);
    // A wedge: accept where a uniform height in the layer lies under the density.
    const double x = u * l.x[i];
    const double f = Density(x);
    const double lo = Density(l.x[i]), hi = Density(l.x[i + 1]);
    if (lo + Unit(more) * (hi - lo) < f) return x;
  }
}

NormalPair HashNormalPair(uint64_t key) {
  return {ZigguratNormal(key), ZigguratNormal(key ^ kSecond)};
}

}  // namespace galio
