#include "estimator/relocalization/map_tracker.h"

#include <cmath>

#include "common/config_check.h"
#include "common/units.h"

namespace galio {
namespace {

const MapTrackingConfig& Checked(const MapTrackingConfig& c) {
  CheckConfigRanges(c, "MapTrackingConfig");
  return c;
}

VoxelMapConfig WholeMap(VoxelMapConfig c) {
  c.keep_radius_m = 1e4;  // nothing is ever removed: the map is the whole saved map
  return c;
}

}  // namespace

const char* MapTrackStateName(MapTrackState s) {
  switch (s) {
    case MapTrackState::kSearching:
      return "searching";
    case MapTrackState::kTracking:
      return "tracking";
  }
  return "unknown";
}

MapTracker::MapTracker(const std::vector<MapKeyframe>& keyframes, const MapTrackingConfig& config,
                       const RelocalizationConfig& relocalization)
    : config_(Checked(config)),
      relocalization_config_(relocalization),
      relocalizer_(keyframes, relocalization),
      confirmer_(relocalization),
      query_(relocalization.query_revolutions),
      map_(WholeMap(config.map)),
      registration_(config.registration) {
  for (const MapKeyframe& k : keyframes) map_.InsertScan(k.features_imu, k.T_map_imu);
}

MapTrackResult MapTracker::Update(const FeatureCloud& features_imu,
                                  const Eigen::Isometry3d& T_odom_imu,
                                  const std::optional<Eigen::Vector2d>& prior_xy) {
  MapTrackResult r;
  if (T_map_odom_) {
    Track(features_imu, T_odom_imu, &r);
  } else {
    Search(features_imu, T_odom_imu, prior_xy, &r);
  }
  r.state = state();
  r.T_map_odom = T_map_odom_;
  return r;
}

void MapTracker::Search(const FeatureCloud& features_imu, const Eigen::Isometry3d& T_odom_imu,
                        const std::optional<Eigen::Vector2d>& prior_xy, MapTrackResult* r) {
  query_.Add(features_imu, T_odom_imu);
  // The first revolution is an attempt; then every search_every-th.
  if (since_attempt_ > 0 && since_attempt_ < config_.search_every) {
    ++since_attempt_;
    return;
  }
  since_attempt_ = 1;
  r->attempt = relocalizer_.Relocalize(query_.Query(), T_odom_imu.rotation(), prior_xy);
  const std::optional<Eigen::Isometry3d> T_map_odom = confirmer_.Add(*r->attempt, T_odom_imu);
  if (!T_map_odom) return;
  T_map_odom_ = *T_map_odom;
  rejected_ = 0;
  r->relocalized = true;
  r->T_map_imu = r->attempt->T_map_imu;
  r->registered = true;
  r->match_fraction = r->attempt->match_fraction;
}

void MapTracker::Track(const FeatureCloud& features_imu, const Eigen::Isometry3d& T_odom_imu,
                       MapTrackResult* r) {
  const Eigen::Isometry3d predicted = *T_map_odom_ * T_odom_imu;
  FeatureCloud query;
  query.edges = features_imu.edges;
  query.poles = features_imu.poles;
  query.surfaces = ThinEvenly(features_imu.surfaces, config_.max_query_surfaces);
  query.ground = ThinEvenly(features_imu.ground, config_.max_query_ground);
  PosePrior prior;
  prior.T_prior = predicted;
  const double sp = config_.prior_translation_sigma_m;
  const double sr = DegToRad(config_.prior_rotation_sigma_deg);
  prior.information.diagonal() << 1 / (sp * sp), 1 / (sp * sp), 1 / (sp * sp), 1 / (sr * sr),
      1 / (sr * sr), 1 / (sr * sr);
  const ScanToMapResult reg = registration_.Register(query, predicted, map_, &prior);
  const int matched = reg.correspondences[0] + reg.correspondences[1] + reg.correspondences[2];
  r->match_fraction = matched / static_cast<double>(std::max<size_t>(1, query.size()));
  const Eigen::Isometry3d d = predicted.inverse() * reg.T_world_imu;
  const bool accepted =
      reg.success && matched >= config_.min_matches &&
      r->match_fraction >= config_.min_match_fraction &&
      d.translation().norm() <= config_.max_correction_m &&
      Eigen::AngleAxisd(d.rotation()).angle() <= DegToRad(config_.max_correction_deg);
  if (accepted) {
    rejected_ = 0;
    // On an open quay that sees the ground alone, position along the ground and heading stay
    // the odometry's instead of following the registration along directions it cannot see
    // (the prior holds them only to 0.1 m a revolution).
    const Eigen::Isometry3d T_map_imu =
        config_.project_degenerate
            ? NonDegenerateCorrection(predicted, reg.T_world_imu, reg.degeneracy)
            : reg.T_world_imu;
    T_map_odom_ = T_map_imu * T_odom_imu.inverse();
    r->T_map_imu = T_map_imu;
    r->registered = true;
    return;
  }
  r->T_map_imu = predicted;
  if (++rejected_ >= config_.lost_after) {
    r->lost = true;
    Reset();
  }
}

void MapTracker::Reset() {
  T_map_odom_.reset();
  confirmer_ = RelocalizationConfirmer(relocalization_config_);
  query_.Clear();
  since_attempt_ = 0;
  rejected_ = 0;
}

void MapTracker::TransformOdometry(const Eigen::Isometry3d& T_new_old) {
  if (T_map_odom_) *T_map_odom_ = *T_map_odom_ * T_new_old.inverse();
  confirmer_.TransformOdometry(T_new_old);
  query_.TransformOdometry(T_new_old);
}

}  // namespace galio
