// Per-ray randomness of the VLP-16 model: standard normals as pure functions of a 64-bit key,
// so that a ray's noise depends on the ray alone, never on threads or call order.
//
// Ziggurat method (G. Marsaglia and W. W. Tsang, "The Ziggurat Method for Generating Random
// Variables", J. Stat. Softw. 5(8), 2000; layout of J. A. Doornik, "An Improved Ziggurat
// Method to Generate Normal Random Samples", 2005): the half-normal density is covered by 128
// layers of equal area, the bottom one including the tail beyond r = 3.4426. A draw picks a
// layer and a position in it; in 98.8 % of draws the position lies under the density, and the
// draw is one multiplication, with no logarithm, square root or division. The rest are decided
// exactly (the wedges by the density itself, the tail by Marsaglia's exponential method), so the
// distribution is exactly normal, up to the 53-bit resolution of the positions.
#pragma once

#include <cstdint>

namespace galio {

// One standard normal from `key`. Further bits, when a draw is rejected, come from hashes of
// the key with a counter.
double ZigguratNormal(uint64_t key);

// Two independent standard normals from one key (range and intensity noise of one ray).
struct NormalPair {
  double a, b;
};
NormalPair HashNormalPair(uint64_t key);

}  // namespace galio
