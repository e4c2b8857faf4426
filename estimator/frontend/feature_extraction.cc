#include "estimator/frontend/feature_extraction.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/params.h"
#include "common/stopwatch.h"
#include "estimator/frontend/narrow_objects.h"
#include "estimator/frontend/point_flags.h"

namespace galio {
namespace {

const FeatureExtractionConfig& Checked(const FeatureExtractionConfig& c) {
  const FeatureSelectionConfig& s = c.selection;
  const auto check = [](bool ok, const std::string& what) {
    if (!ok) throw ConfigError("feature selection: " + what);
  };
  check(s.num_sectors >= 1 && s.num_sectors <= c.image.num_columns,
        "num_sectors must be in [1, image.num_columns]");
  check(s.max_edges_per_sector >= 0, "max_edges_per_sector must be >= 0");
  check(s.max_surfaces_per_sector >= 0, "max_surfaces_per_sector must be >= 0");
  check(s.edge_threshold >= 0, "edge_threshold must be >= 0");
  check(s.surface_threshold >= 0, "surface_threshold must be >= 0");
  check(s.range_noise_m >= 0, "range_noise_m must be >= 0");
  check(s.edge_noise_sigmas >= 0, "edge_noise_sigmas must be >= 0");
  check(s.edge_support_ratio >= 0 && s.edge_support_ratio <= 1,
        "edge_support_ratio must be in [0, 1]");
  check(s.suppression_radius >= 0, "suppression_radius must be >= 0");
  check(s.suppression_break_m >= 0, "suppression_break_m must be >= 0");
  check(s.narrow_max_width_m >= 0, "narrow_max_width_m must be >= 0");
  check(s.narrow_break_m > 0, "narrow_break_m must be > 0");
  check(s.narrow_min_range_m <= s.narrow_max_range_m,
        "narrow_min_range_m must be <= narrow_max_range_m");
  return c;
}

NarrowObjectLimits NarrowLimits(const FeatureSelectionConfig& s) {
  NarrowObjectLimits limits;
  limits.max_width_m = s.narrow_max_width_m;
  limits.break_m = s.narrow_break_m;
  limits.min_range_m = s.narrow_min_range_m;
  limits.max_range_m = s.narrow_max_range_m;
  return limits;
}

}  // namespace

FeatureExtractor::FeatureExtractor(const FeatureExtractionConfig& config)
    : config_(Checked(config)),
      image_(config.image),
      ground_(config.ground),
      smoothness_evaluator_(config.smoothness, config.image.num_columns),
      voxel_(config.selection.less_flat_voxel_m),
      narrow_(NarrowLimits(config.selection)) {
  // Standard deviation of c from range noise alone, times r (smoothness.h).
  const double h2 = 2.0 * config_.smoothness.half_window;
  noise_floor_ =
      static_cast<float>(config_.selection.edge_noise_sigmas * config_.selection.range_noise_m *
                         std::sqrt(h2 * (h2 + 1)) / h2);
  const size_t cells = static_cast<size_t>(config_.image.num_rings) * config_.image.num_columns;
  flags_.reserve(cells);
  smoothness_.reserve(cells);
  fold_.reserve(cells);
  less_flat_xyz_.reserve(cells);
  less_flat_index_.reserve(cells);
  chosen_.reserve(cells);
  ranked_.reserve(config_.image.num_columns);
}

ScanFeatures FeatureExtractor::Extract(const LidarScan& scan) {
  ScanFeatures out;
  Extract(scan, &out);
  return out;
}

void FeatureExtractor::Extract(const LidarScan& scan, ScanFeatures* out) {
  using namespace point_flags;
  const WallClock::time_point t0 = WallClock::now();
  out->Clear();
  out->t_start = scan.t_start;
  out->t_end = scan.t_end;

  image_.Build(scan);
  const int n = static_cast<int>(image_.points().size());
  flags_.assign(n, 0);
  smoothness_.resize(n);
  fold_.resize(n);
  const WallClock::time_point t1 = WallClock::now();

  out->ground_plane = ground_.Segment(image_, &flags_);
  const WallClock::time_point t2 = WallClock::now();

  smoothness_evaluator_.Evaluate(image_, &smoothness_, &fold_, &flags_);
  // Without a road plane the column test is the only ground evidence: keep its candidates
  // out of the edges at least.
  const uint8_t edge_excluded = out->ground_plane.valid ? 0 : kGroundCandidate;
  const int cols = image_.num_columns();
  const int sectors = config_.selection.num_sectors;
  for (int ring = 0; ring < image_.num_rings(); ++ring) {
    const int rb = image_.RingBegin(ring), re = image_.RingEnd(ring);
    int b = rb;
    for (int s = 0; s < sectors; ++s) {
      const int end_col = static_cast<int>(static_cast<int64_t>(cols) * (s + 1) / sectors);
      int e = b;
      while (e < re && image_.points()[e].column < end_col) ++e;
      SelectSector(b, e, rb, re, edge_excluded, out);
      b = e;
    }
  }
  SelectNarrowObjects(out);

  // Less flat: every usable non-ground return that is not edge-like, thinned by voxels.
  less_flat_xyz_.clear();
  less_flat_index_.clear();
  constexpr uint8_t kUnusable = kGround | kNearGround | kOccluded | kBeamParallel;
  for (int ring = 0; ring < image_.num_rings(); ++ring) {
    const int rb = image_.RingBegin(ring), re = image_.RingEnd(ring);
    for (int i = rb; i < re; ++i) {
      if (flags_[i] & kGround) out->ground.push_back(ToFeature(i));
      if ((flags_[i] & kUnusable) || !(flags_[i] & kHasCurvature) || EdgeLike(i, rb, re)) continue;
      less_flat_xyz_.push_back(image_.points()[i].p);
      less_flat_index_.push_back(i);
    }
  }
  voxel_.Downsample(less_flat_xyz_, &chosen_);
  for (const int32_t k : chosen_) out->surfaces_less_flat.push_back(ToFeature(less_flat_index_[k]));
  const WallClock::time_point t3 = WallClock::now();

  FrontendStats& st = out->stats;
  st.input_points = image_.input_points();
  st.image_points = n;
  st.rejected_points = image_.rejected_points();
  st.ground_candidates = ground_.num_candidates();
  st.image_ms = Ms(t0, t1);
  st.ground_ms = Ms(t1, t2);
  st.features_ms = Ms(t2, t3);
  st.total_ms = Ms(t0, t3);
}

bool FeatureExtractor::EdgeLike(int i, int ring_begin, int ring_end) const {
  const float s = fold_[i];
  const float c = std::abs(s);
  const std::vector<ImagePoint>& pts = image_.points();
  if (!(c > config_.selection.edge_threshold && c * pts[i].range > noise_floor_)) return false;
  const float support = static_cast<float>(config_.selection.edge_support_ratio) * c;
  if (support <= 0) return true;
  const int max_step = 1 + config_.smoothness.max_missing;
  for (const int k : {i - 1, i + 1}) {
    if (k < ring_begin || k >= ring_end || std::abs(pts[k].column - pts[i].column) > max_step) {
      continue;
    }
    if (!(flags_[k] & point_flags::kHasCurvature)) continue;
    if ((s > 0 ? fold_[k] : -fold_[k]) >= support) return true;
  }
  return false;
}

void FeatureExtractor::SelectSector(int b, int e, int ring_begin, int ring_end,
                                    uint8_t edge_excluded, ScanFeatures* out) {
  using namespace point_flags;
  constexpr uint8_t kNever = kGround | kNearGround | kOccluded | kBeamParallel | kPicked;
  const FeatureSelectionConfig& sel = config_.selection;

  // Edges: the sharpest first.
  ranked_.clear();
  for (int i = b; i < e; ++i) {
    if ((flags_[i] & (kNever | edge_excluded)) || !(flags_[i] & kHasCurvature)) continue;
    if (EdgeLike(i, ring_begin, ring_end)) ranked_.push_back({-Sharpness(i), i});
  }
  const int edges = PickLowest(sel.max_edges_per_sector, 0, ring_begin, ring_end, &out->edges);

  // Surfaces: the flattest first.
  ranked_.clear();
  const float surface_threshold = static_cast<float>(sel.surface_threshold);
  for (int i = b; i < e; ++i) {
    if ((flags_[i] & kNever) || !(flags_[i] & kHasCurvature)) continue;
    if (Curvature(i) < surface_threshold && !EdgeLike(i, ring_begin, ring_end)) {
      ranked_.push_back({Curvature(i), i});
    }
  }
  PickLowest(sel.max_surfaces_per_sector, edges, ring_begin, ring_end, &out->surfaces);
}

void FeatureExtractor::SelectNarrowObjects(ScanFeatures* out) {
  using namespace point_flags;
  // Independent of LOAM's picks: a crane leg's nearest corner may be an edge too, matched to
  // the line its own neighbours fit, which far away runs across the leg.
  narrow_.Find(image_, flags_, kGround | kNearGround | kGroundCandidate, &narrow_returns_);
  for (const NarrowObjectReturn& n : narrow_returns_) {
    FeaturePoint f = ToFeature(n.index);
    f.p *= 1.0f + n.half_width / image_.points()[n.index].range;
    out->poles.push_back(f);
  }
}

int FeatureExtractor::PickLowest(int max_picks, int earlier_picks, int ring_begin, int ring_end,
                                 std::vector<FeaturePoint>* out) {
  // Each examined candidate is either picked or blocked, and at most 2r + 1 returns are
  // blocked per pick (this call's, the earlier ones in this sector), plus r from picks in the
  // previous sector: so only that many of the smallest keys can matter, and only they need
  // sorting.
  const int r = config_.selection.suppression_radius;
  const size_t needed = static_cast<size_t>(max_picks) * (2 * r + 1) +
                        static_cast<size_t>(earlier_picks) * (2 * r + 1) + r;
  const auto less = [](const Ranked& a, const Ranked& b) { return a.c < b.c; };
  auto last = ranked_.end();
  if (ranked_.size() > needed) {
    last = ranked_.begin() + needed;
    std::nth_element(ranked_.begin(), last, ranked_.end(), less);
  }
  std::sort(ranked_.begin(), last, less);
  int picked = 0;
  for (auto it = ranked_.begin(); it != last && picked < max_picks; ++it) {
    if (flags_[it->index] & point_flags::kPicked) continue;  // blocked by a better neighbour
    out->push_back(ToFeature(it->index));
    Suppress(it->index, ring_begin, ring_end);
    ++picked;
  }
  return picked;
}

void FeatureExtractor::Suppress(int i, int ring_begin, int ring_end) {
  // Blocking stops at a gap or a depth jump: what lies beyond belongs to another surface.
  const std::vector<ImagePoint>& pts = image_.points();
  const int max_step = 1 + config_.smoothness.max_missing;
  const float jump = static_cast<float>(config_.selection.suppression_break_m);
  flags_[i] |= point_flags::kPicked;
  for (const int step : {-1, 1}) {
    int k = i;
    for (int m = 0; m < config_.selection.suppression_radius; ++m) {
      const int next = k + step;
      if (next < ring_begin || next >= ring_end) break;
      if (std::abs(pts[next].column - pts[k].column) > max_step) break;
      if (std::abs(pts[next].range - pts[k].range) > jump) break;
      k = next;
      flags_[k] |= point_flags::kPicked;
    }
  }
}

FeaturePoint FeatureExtractor::ToFeature(int i) const {
  const ImagePoint& q = image_.points()[i];
  FeaturePoint f;
  f.p = q.p;
  f.time = q.time;
  f.ring = q.ring;
  f.curvature = (flags_[i] & point_flags::kHasCurvature) ? Curvature(i) : -1.0f;
  return f;
}

}  // namespace galio
