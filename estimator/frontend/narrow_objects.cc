#include "estimator/frontend/narrow_objects.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace galio {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// Whether the return at index k, next to the run's end e in ring [rb, re), bounds the run: no
// return in the adjacent column, or one farther by more than break_m.
bool Bounds(const std::vector<ImagePoint>& pts, int k, int e, int rb, int re, float break_m) {
  if (k < rb || k >= re) return true;
  if (std::abs(pts[k].column - pts[e].column) > 1) return true;
  return pts[k].range > pts[e].range + break_m;
}

}  // namespace

void NarrowObjectFinder::RingRuns(const RangeImage& image, const std::vector<uint8_t>& flags,
                                  uint8_t excluded, int ring) {
  const std::vector<ImagePoint>& pts = image.points();
  const int rb = image.RingBegin(ring), re = image.RingEnd(ring);
  const float break_m = static_cast<float>(limits_.break_m);
  const double column_rad = kTwoPi / image.num_columns();
  // A run that could continue across the column wrap is skipped rather than judged by half.
  const bool wraps =
      re > rb && pts[rb].column == 0 && pts[re - 1].column == image.num_columns() - 1;
  for (int a = rb; a < re;) {
    int b = a;
    bool usable = !(flags[a] & excluded);
    while (b + 1 < re && pts[b + 1].column - pts[b].column == 1 &&
           std::abs(pts[b + 1].range - pts[b].range) < break_m) {
      ++b;
      usable = usable && !(flags[b] & excluded);
    }
    if (usable && !(wraps && (a == rb || b == re - 1)) && Bounds(pts, a - 1, a, rb, re, break_m) &&
        Bounds(pts, b + 1, b, rb, re, break_m)) {
      const int mid = (a + b) / 2;
      const int columns = pts[b].column - pts[a].column + 1;
      const double range = pts[mid].range;
      const double width = columns * column_rad * range;
      if (width <= limits_.max_width_m && range >= limits_.min_range_m &&
          range <= limits_.max_range_m) {
        runs_[ring].push_back(
            {mid, pts[mid].column, columns, pts[mid].range, static_cast<float>(width)});
      }
    }
    a = b + 1;
  }
}

void NarrowObjectFinder::Find(const RangeImage& image, const std::vector<uint8_t>& flags,
                              uint8_t excluded, std::vector<NarrowObjectReturn>* out) {
  out->clear();
  if (limits_.max_width_m <= 0) return;
  runs_.resize(image.num_rings());
  for (int ring = 0; ring < image.num_rings(); ++ring) {
    runs_[ring].clear();
    RingRuns(image, flags, excluded, ring);
  }
  const float break_m = static_cast<float>(limits_.break_m);
  // Whether `run` has a counterpart among `other` (another ring's runs, in column order).
  const auto stacked = [break_m](const Run& run, const std::vector<Run>& other) {
    const int reach = std::max(2, run.columns);
    const auto first = std::lower_bound(other.begin(), other.end(), run.column - reach,
                                        [](const Run& r, int c) { return r.column < c; });
    for (auto it = first; it != other.end() && it->column <= run.column + reach; ++it) {
      if (std::abs(it->range - run.range) <= break_m) return true;
    }
    return false;
  };
  for (int ring = 0; ring < image.num_rings(); ++ring) {
    for (const Run& run : runs_[ring]) {
      const bool below = ring > 0 && stacked(run, runs_[ring - 1]);
      const bool above = ring + 1 < image.num_rings() && stacked(run, runs_[ring + 1]);
      if (below || above) out->push_back({run.middle, 0.5f * run.width});
    }
  }
}

}  // namespace galio
