// Narrow objects: poles, light masts, crane legs. Where the LiDAR sees only the road (an open
// quay, a car park), a few of them 30-90 m away are all that fixes the position along the road,
// yet LOAM's selection never sees them: a ring crosses a 0.3-1.5 m wide object in 1-10 returns
// with the sky (no return) or a far background on either side, too few for a contiguous
// smoothness window (smoothness.h).
//
// A run is a maximal stretch of returns in consecutive columns of one ring whose ranges step by
// less than break_m. It is a narrow object's when
//   - each end is bounded by a missing return or by a neighbour more than break_m farther
//     (a silhouette; a nearer neighbour means the run is partly hidden, its ends the
//     occluder's),
//   - it spans at most max_width_m (columns times the column angle times its range),
//   - its middle return lies between min_range_m and max_range_m: nearer, a mast spans enough
//     columns for LOAM's own selection, and a vehicle passing close by breaks into short runs,
//   - none of its returns is ground or near the ground, and
//   - the ring above or below has such a run within max(2, its column count) columns and
//     break_m in range: something standing, not one ring's glimpse of a wall's top or a kerb.
// The run's middle return stands for it, moved along its ray by half the run's width: the
// object's axis rather than its near face, which turns with the viewpoint as the car passes a
// mast (by up to its radius), while the axis stays put.
#pragma once

#include <cstdint>
#include <vector>

#include "estimator/frontend/range_image.h"

namespace galio {

struct NarrowObjectLimits {
  double max_width_m = 2.0;    // [m]
  double break_m = 1.0;        // [m]
  double min_range_m = 10.0;   // [m]
  double max_range_m = 100.0;  // [m]
};

struct NarrowObjectReturn {
  int32_t index;     // into image.points(): the run's middle return
  float half_width;  // half the run's width: the return lies this much nearer than the axis [m]
};

// Reused scan after scan: it keeps its buffers, so once it has seen the largest scan it does not
// allocate.
class NarrowObjectFinder {
 public:
  explicit NarrowObjectFinder(const NarrowObjectLimits& limits) : limits_(limits) {}

  // Replaces *out by the narrow objects' runs, ring by ring. flags: point_flags per image point;
  // a return with any of `excluded` set breaks no run but disqualifies the run it belongs to.
  void Find(const RangeImage& image, const std::vector<uint8_t>& flags, uint8_t excluded,
            std::vector<NarrowObjectReturn>* out);

 private:
  struct Run {
    int32_t middle;  // index into image.points()
    int32_t column;  // the middle return's
    int32_t columns;
    float range;  // the middle return's [m]
    float width;  // [m]
  };

  // Appends the narrow runs of one ring to runs_[ring].
  void RingRuns(const RangeImage& image, const std::vector<uint8_t>& flags, uint8_t excluded,
                int ring);

  NarrowObjectLimits limits_;
  std::vector<std::vector<Run>> runs_;  // per ring, in column order
};

}  // namespace galio
