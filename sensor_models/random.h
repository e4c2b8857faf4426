// Deterministic randomness. Sequential streams use std::mt19937_64 seeded from a named
// stream; per-ray noise uses a counter-based hash so results do not depend on threads.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace galio {

// SplitMix64 finaliser: a good 64-bit mix for counter-based generation.
inline uint64_t Mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

inline uint64_t HashCombine(uint64_t a, uint64_t b) { return Mix64(a ^ Mix64(b)); }

// A seed for one named stream ("imu", "gps", ...) of a run seeded with `seed`.
inline uint64_t StreamSeed(uint64_t seed, const std::string& stream) {
  uint64_t h = 1469598103934665603ULL;  // FNV-1a of the name
  for (unsigned char c : stream) h = (h ^ c) * 1099511628211ULL;
  return HashCombine(seed, h);
}

// Uniform in [0, 1) from a key.
inline double HashUniform(uint64_t key) {
  return static_cast<double>(Mix64(key) >> 11) * (1.0 / 9007199254740992.0);
}

// Standard normal from a key (Box-Muller on two derived uniforms).
inline double HashNormal(uint64_t key) {
  const double u1 = HashUniform(key ^ 0x5bd1e995ULL);
  const double u2 = HashUniform(key + 0x27d4eb2f165667c5ULL);
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace galio
