// Localisation in a saved map: find the vehicle (relocalizer.h, confirmed over several
// revolutions), then follow it by registering every revolution against the map's keyframes.
//
// The odometry keeps running on its own local map; this adds where the odometry frame sits in
// the map (T_map_odom). While searching, every search_every-th revolution is an attempt at
// relocalisation (with a position prior when one is given). Once one is confirmed, each
// revolution's features are registered against one voxel map of all the map's keyframes, from
// the pose the odometry predicts (T_map_odom T_odom_imu) and with that prediction as a prior,
// so a direction the features leave open (a long featureless wall) stays where the odometry
// put it; an accepted registration's correction in such a direction is dropped (degeneracy.h),
// so the ground's noise does not walk the pose there either. An accepted registration is the
// revolution's pose in the map and moves T_map_odom; a rejected one leaves the prediction. After
// lost_after rejections in a row, or when the odometry was re-anchored (Reset()), the tracker
// searches again.
//
//   MapTracker tracker(map.keyframes, config.map_tracking, config.relocalization);
//   MapTrackResult r = tracker.Update(features_imu, T_odom_imu, gps_xy_in_map);
//   if (r.T_map_imu) ...  // in the map's frame
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "estimator/mapping/session_map.h"
#include "estimator/mapping/voxel_map.h"
#include "estimator/registration/scan_to_map.h"
#include "estimator/relocalization/query_accumulator.h"
#include "estimator/relocalization/relocalization_confirmer.h"
#include "estimator/relocalization/relocalizer.h"

namespace galio {

struct MapTrackingConfig {
  int search_every = 2;  // revolutions between relocalisation attempts while searching [-]
  // The revolution's features registered against the map, thinned for speed.
  int max_query_surfaces = 1000;  // [-]
  int max_query_ground = 300;     // [-]
  // The odometry's prediction as a prior: it drifts about 0.05 % of the distance, a few
  // millimetres between two revolutions, so these are loose; they matter only in directions
  // the features do not fix.
  double prior_translation_sigma_m = 0.1;  // [m]
  double prior_rotation_sigma_deg = 0.5;   // [deg]
  // A registration is accepted when it matches this share of the features (0.8-0.95 in a
  // map of the same place, less where traffic has moved) and moves the prediction less than
  // this.
  double min_match_fraction = 0.5;  // [-]
  int min_matches = 100;            // [-]
  double max_correction_m = 0.5;    // [m]
  double max_correction_deg = 2.0;  // [deg]
  int lost_after = 20;              // rejected registrations in a row: search again [-]
  // An accepted registration moves the prediction only in the directions its features fix
  // (registration.degeneracy); the others stay the odometry's.
  bool project_degenerate = true;
  ScanToMapConfig registration;
  VoxelMapConfig map;  // all keyframes at their map poses

  template <class V>
  void VisitParams(V& v) {
    v.Int("search_every", &search_every, "", 1, 1000,
          "revolutions between relocalisation attempts while searching");
    v.Int("max_query_surfaces", &max_query_surfaces, "", 10, 1000000,
          "surface points of a revolution registered against the map");
    v.Int("max_query_ground", &max_query_ground, "", 0, 1000000,
          "ground points of a revolution registered against the map");
    v.Double("prior_translation_sigma_m", &prior_translation_sigma_m, "m", 1e-4, 100,
             "sigma of the odometry's predicted position in the map registration");
    v.Double("prior_rotation_sigma_deg", &prior_rotation_sigma_deg, "deg", 1e-4, 180,
             "sigma of the odometry's predicted attitude in the map registration");
    v.Double("min_match_fraction", &min_match_fraction, "", 0, 1,
             "an accepted map registration matches at least this share of the features");
    v.Int("min_matches", &min_matches, "", 6, 1000000,
          "an accepted map registration matches at least this many features");
    v.Double("max_correction_m", &max_correction_m, "m", 0.001, 100,
             "an accepted map registration moved the prediction at most this far");
    v.Double("max_correction_deg", &max_correction_deg, "deg", 0.001, 180,
             "and turned it at most this much");
    v.Int("lost_after", &lost_after, "", 1, 100000,
          "rejected map registrations in a row after which the vehicle is searched again");
    v.Bool("project_degenerate", &project_degenerate,
           "a map registration corrects the prediction only in the directions it fixes");
    v.Group("registration", &registration);
    v.Group("map", &map);
  }
};

enum class MapTrackState { kSearching, kTracking };
const char* MapTrackStateName(MapTrackState s);

struct MapTrackResult {
  MapTrackState state = MapTrackState::kSearching;  // after this revolution
  bool relocalized = false;                         // this revolution confirmed a relocalisation
  bool lost = false;                                // this revolution gave up tracking
  bool registered = false;                          // its map registration was accepted
  double match_fraction = 0;
  // Tracking: the revolution's IMU pose in the map (registered, or predicted when rejected).
  std::optional<Eigen::Isometry3d> T_map_imu;
  std::optional<Eigen::Isometry3d> T_map_odom;
  std::optional<RelocalizationResult> attempt;  // a relocalisation attempt's result
};

class MapTracker {
 public:
  // `keyframes` must outlive the tracker. Throws ConfigError for a bad configuration.
  MapTracker(const std::vector<MapKeyframe>& keyframes, const MapTrackingConfig& config,
             const RelocalizationConfig& relocalization);

  // One revolution: its de-skewed features in the IMU frame, its odometry pose, and
  // optionally a horizontal position in the map frame (a GPS fix) to search around.
  MapTrackResult Update(const FeatureCloud& features_imu, const Eigen::Isometry3d& T_odom_imu,
                        const std::optional<Eigen::Vector2d>& prior_xy = {});
  // The odometry was re-anchored (recovery): where it sits in the map is unknown again.
  void Reset();
  // The odometry frame changed (re-levelled: x_new = T_new_old x_old).
  void TransformOdometry(const Eigen::Isometry3d& T_new_old);

  MapTrackState state() const {
    return T_map_odom_ ? MapTrackState::kTracking : MapTrackState::kSearching;
  }
  size_t map_points() const { return map_.NumPoints(); }

 private:
  void Search(const FeatureCloud& features_imu, const Eigen::Isometry3d& T_odom_imu,
              const std::optional<Eigen::Vector2d>& prior_xy, MapTrackResult* r);
  void Track(const FeatureCloud& features_imu, const Eigen::Isometry3d& T_odom_imu,
             MapTrackResult* r);

  MapTrackingConfig config_;
  RelocalizationConfig relocalization_config_;
  Relocalizer relocalizer_;
  RelocalizationConfirmer confirmer_;
  QueryAccumulator query_;
  VoxelMap map_;
  ScanToMap registration_;
  std::optional<Eigen::Isometry3d> T_map_odom_;
  int since_attempt_ = 0;  // revolutions since the last relocalisation attempt
  int rejected_ = 0;       // map registrations rejected in a row
};

}  // namespace galio
