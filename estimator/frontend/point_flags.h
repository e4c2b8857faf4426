// Per-point labels the front-end stages share, one byte per range-image point, as bits.
#pragma once

#include <cstdint>

namespace galio {
namespace point_flags {

constexpr uint8_t kGroundCandidate = 1 << 0;  // passed the column-wise ground test
constexpr uint8_t kGround = 1 << 1;           // candidate and on the fitted road plane
constexpr uint8_t kNearGround = 1 << 2;       // on the road plane but not a candidate
constexpr uint8_t kHasCurvature = 1 << 3;     // a full, contiguous smoothness window exists
constexpr uint8_t kOccluded = 1 << 4;         // far side of a depth jump: unreliable edge
constexpr uint8_t kBeamParallel = 1 << 5;     // surface nearly parallel to the beam
constexpr uint8_t kPicked = 1 << 6;           // picked as a feature or blocked by one

}  // namespace point_flags
}  // namespace galio
