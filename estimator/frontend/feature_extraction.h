// The LiDAR front end: one scan in, LOAM features (Zhang & Singh 2014, section V-A), road
// points and the road plane out. Reads like the pipeline:
//   range image -> ground segmentation -> smoothness -> per-sector selection -> narrow objects
//   -> voxel filter.
//
// Selection: every ring is cut into num_sectors equal azimuth sectors. In each, up to
// max_edges_per_sector returns with the largest fold |f| (smoothness.h: LOAM's smoothness
// less what a plane at that incidence gives), above both edge_threshold and the range-noise
// floor and supported by a neighbour, become edges; then up to max_surfaces_per_sector with
// the smallest smoothness c below surface_threshold become surfaces. Every pick blocks its
// suppression_radius neighbours on either side, so features spread over the scan instead of
// clustering on the sharpest corner. Ground, near-ground, occluded and beam-parallel returns
// are never picked.
//
// Support: at a corner the range profile folds over several returns, so the neighbours'
// fold has the same sign and about 2/3 of the corner's (smoothness.h: 20/30 for h = 5).
// A single range error gives its own return a large smoothness but its neighbours only a
// tenth of it, with the opposite sign; requiring a supporting neighbour removes those, the
// most common false edges on walls near the sensor.
//
// One FeatureExtractor per sensor, reused for every scan: it owns all buffers, so once it has
// seen a scan of the largest size it does not allocate (apart from growing `out`).
#pragma once

#include <cstdint>
#include <vector>

#include "common/sensor_data.h"
#include "estimator/frontend/ground_segmentation.h"
#include "estimator/frontend/narrow_objects.h"
#include "estimator/frontend/range_image.h"
#include "estimator/frontend/scan_features.h"
#include "estimator/frontend/smoothness.h"
#include "estimator/frontend/voxel_filter.h"

namespace galio {

struct FeatureSelectionConfig {
  int num_sectors = 6;               // equal azimuth sectors per ring
  int max_edges_per_sector = 4;      // sharpest points kept per ring and sector
  int max_surfaces_per_sector = 8;   // flattest points kept per ring and sector
  double edge_threshold = 0.005;     // smallest fold of an edge (dimensionless; a right-
                                     // angle corner gives >= 0.0105 at 0.2 deg columns)
  double surface_threshold = 0.005;  // largest smoothness of a surface point (dimensionless)
  double range_noise_m = 0.015;      // 1-sigma range noise of the sensor [m]
  double edge_noise_sigmas = 4.0;    // an edge's fold must also exceed this many sigmas of
                                     // the smoothness noise from range noise
  double edge_support_ratio = 0.5;   // a neighbour's fold, same sign, must reach this
                                     // fraction of an edge's (0: no check)
  int suppression_radius = 5;        // neighbours on either side blocked by a pick
  double suppression_break_m = 0.3;  // a range step this large ends the blocking: beyond it
                                     // lies another surface [m]
  double less_flat_voxel_m = 0.2;    // voxel edge of the less-flat set [m]
  // Narrow objects (poles, masts, crane legs): a ring crosses them in a run of returns too
  // short for a smoothness window, with nothing or only something farther on either side.
  double narrow_max_width_m = 2.0;  // widest run taken as a narrow object [m]; 0: none
  double narrow_break_m = 1.0;      // a neighbour this much farther bounds a run [m]
  double narrow_min_range_m = 10;   // nearer or farther narrow objects are left out
  double narrow_max_range_m = 100;  // (narrow_objects.h) [m]

  template <class V>
  void VisitParams(V& v) {
    v.Int("num_sectors", &num_sectors, "", 1, 360, "azimuth sectors per ring");
    v.Int("max_edges_per_sector", &max_edges_per_sector, "", 0, 1000,
          "edges kept per ring and sector");
    v.Int("max_surfaces_per_sector", &max_surfaces_per_sector, "", 0, 1000,
          "surface points kept per ring and sector");
    v.Double("edge_threshold", &edge_threshold, "", 0, 10, "smallest fold of an edge");
    v.Double("surface_threshold", &surface_threshold, "", 0, 10,
             "largest smoothness of a surface point");
    v.Double("range_noise_m", &range_noise_m, "m", 0, 1, "range noise sigma of the sensor");
    v.Double("edge_noise_sigmas", &edge_noise_sigmas, "", 0, 100,
             "edge fold must exceed this many sigmas of the smoothness noise");
    v.Double("edge_support_ratio", &edge_support_ratio, "", 0, 1,
             "fraction of an edge's fold a neighbour must share");
    v.Int("suppression_radius", &suppression_radius, "", 0, 50,
          "neighbours on either side blocked by a pick");
    v.Double("suppression_break_m", &suppression_break_m, "m", 0, 100,
             "range step between neighbours that ends a pick's blocking");
    v.Double("less_flat_voxel_m", &less_flat_voxel_m, "m", 0.01, 10,
             "voxel edge of the less-flat surface set");
    v.Double("narrow_max_width_m", &narrow_max_width_m, "m", 0, 20,
             "widest run of returns taken as a narrow object (pole); 0: none");
    v.Double("narrow_break_m", &narrow_break_m, "m", 0.05, 100,
             "range step to a farther neighbour that bounds a narrow object's run");
    v.Double("narrow_min_range_m", &narrow_min_range_m, "m", 0, 1000,
             "nearest range of a narrow object's middle return");
    v.Double("narrow_max_range_m", &narrow_max_range_m, "m", 0, 1000,
             "farthest range of a narrow object's middle return");
  }
};

struct FeatureExtractionConfig {
  RangeImageConfig image;
  GroundSegmentationConfig ground;
  SmoothnessConfig smoothness;
  FeatureSelectionConfig selection;

  template <class V>
  void VisitParams(V& v) {
    v.Group("image", &image);
    v.Group("ground", &ground);
    v.Group("smoothness", &smoothness);
    v.Group("selection", &selection);
  }
};

class FeatureExtractor {
 public:
  // Throws ConfigError for a configuration outside its documented ranges.
  explicit FeatureExtractor(const FeatureExtractionConfig& config);

  // Replaces *out by the features of `scan` (points in firing order, as LidarScan says).
  // Throws std::runtime_error for a point whose ring the configured sensor does not have.
  void Extract(const LidarScan& scan, ScanFeatures* out);
  ScanFeatures Extract(const LidarScan& scan);

  // The last scan's intermediate results, for diagnostics and tests: the range image, and
  // per image point its point_flags bits and signed smoothness (smoothness.h; 0 where
  // undefined).
  const RangeImage& image() const { return image_; }
  const std::vector<uint8_t>& flags() const { return flags_; }
  const std::vector<float>& smoothness() const { return smoothness_; }
  const std::vector<float>& fold() const { return fold_; }

 private:
  struct Ranked {
    float c;  // sort key: smoothness, negated for edges
    int32_t index;
  };

  // Fold above both thresholds and supported by a neighbour of the same ring.
  bool EdgeLike(int i, int ring_begin, int ring_end) const;
  float Curvature(int i) const { return std::abs(smoothness_[i]); }
  float Sharpness(int i) const { return std::abs(fold_[i]); }
  // Picks the features of points()[b, e), one sector of one ring.
  // The ring's points are points()[ring_begin, ring_end).
  void SelectSector(int b, int e, int ring_begin, int ring_end, uint8_t edge_excluded,
                    ScanFeatures* out);
  // Appends the middle return of each narrow object's run that the ring above or below
  // crosses too (narrow_objects.h) to out->poles.
  void SelectNarrowObjects(ScanFeatures* out);
  // Picks up to max_picks of ranked_ in ascending key order, skipping blocked returns, and
  // appends them to *out; earlier_picks were made before in this sector. Returns the count.
  int PickLowest(int max_picks, int earlier_picks, int ring_begin, int ring_end,
                 std::vector<FeaturePoint>* out);
  // Marks i and its contiguous neighbours within the suppression radius as picked.
  void Suppress(int i, int ring_begin, int ring_end);
  FeaturePoint ToFeature(int i) const;

  FeatureExtractionConfig config_;
  RangeImage image_;
  GroundSegmenter ground_;
  SmoothnessEvaluator smoothness_evaluator_;
  VoxelDownsampler voxel_;
  NarrowObjectFinder narrow_;
  std::vector<NarrowObjectReturn> narrow_returns_;
  float noise_floor_;  // edge noise floor times range [m]: |fold| must exceed noise_floor_ / r
  std::vector<uint8_t> flags_;
  std::vector<float> smoothness_;
  std::vector<float> fold_;
  std::vector<Ranked> ranked_;
  std::vector<Eigen::Vector3f> less_flat_xyz_;  // less-flat candidates before the voxel filter
  std::vector<int32_t> less_flat_index_;        // their indices into image_.points()
  std::vector<int32_t> chosen_;                 // indices into less_flat_xyz_ kept by the filter
};

}  // namespace galio
