#include "estimator/loop/loop_closer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/config_check.h"
#include "common/units.h"

namespace galio {
namespace {

const LoopClosureConfig& Checked(const LoopClosureConfig& c) {
  CheckConfigRanges(c, "LoopClosureConfig");
  return c;
}

size_t CloudBytes(const FeatureCloud& f) {
  return (f.edges.capacity() + f.surfaces.capacity() + f.ground.capacity()) *
         sizeof(Eigen::Vector3d);
}

}  // namespace

const char* LoopOutcomeName(LoopOutcome o) {
  switch (o) {
    case LoopOutcome::kNoSearch:
      return "no_search";
    case LoopOutcome::kNoCandidate:
      return "no_candidate";
    case LoopOutcome::kFailed:
      return "failed";
    case LoopOutcome::kWeak:
      return "weak";
    case LoopOutcome::kInconsistent:
      return "inconsistent";
    case LoopOutcome::kAccepted:
      return "accepted";
  }
  return "unknown";
}

LoopCloser::LoopCloser(const LoopClosureConfig& config)
    : config_(Checked(config)),
      coarse_registration_(config.coarse_registration),
      registration_(config.registration) {
  // Validated here so a bad submap configuration fails at construction, not at the first loop.
  VoxelMap check(config.submap);
  for (const auto& [name, r] : {std::pair<const char*, const ScanToMapConfig*>{
                                    "coarse_registration", &config.coarse_registration},
                                {"registration", &config.registration}}) {
    if (r->correspondence.neighbor_radius_m > config.submap.max_query_radius_m) {
      throw ConfigError(std::string("LoopClosureConfig: ") + name +
                        ".correspondence.neighbor_radius_m exceeds submap.max_query_radius_m");
    }
  }
}

FeatureCloud LoopCloser::Thinned(const FeatureCloud& features) const {
  // Evenly thinned: the map set is dense (every less-flat point, the whole road), and a
  // thousand surface points and a few hundred of the road's pin a pose as well at a fraction
  // of the registration's cost and the keyframes' memory.
  FeatureCloud out;
  out.edges = features.edges;
  out.surfaces = ThinEvenly(features.surfaces, config_.max_keyframe_surfaces);
  out.ground = ThinEvenly(features.ground, config_.max_keyframe_ground);
  return out;
}

std::optional<LoopConstraint> LoopCloser::AddRevolution(double t,
                                                        const Eigen::Isometry3d& T_odom_imu,
                                                        const FeatureCloud& features_body,
                                                        bool tracking, const PoseAt& best_pose_at) {
  if (last_t_ && !(t > *last_t_)) throw std::invalid_argument("LoopCloser: times must increase");
  last_t_ = t;
  if (last_position_) path_m_ += (T_odom_imu.translation() - *last_position_).norm();
  last_position_ = T_odom_imu.translation();
  last_outcome_ = LoopOutcome::kNoSearch;
  if (!config_.enabled || !tracking) return std::nullopt;

  std::optional<LoopConstraint> constraint;
  if (path_m_ - last_attempt_path_m_ >= config_.attempt_spacing_m) {
    const std::optional<Eigen::Isometry3d> T_best_now = best_pose_at(t);
    const int c = T_best_now ? FindCandidate(t, *T_best_now, best_pose_at) : -1;
    last_outcome_ = LoopOutcome::kNoCandidate;
    if (c >= 0) {
      last_attempt_path_m_ = path_m_;
      ++stats_.searches;
      // The submap in the odometry frame, where neighbouring keyframes agree to millimetres.
      VoxelMap submap(config_.submap);
      const int lo = std::max(0, c - config_.submap_keyframes);
      const int hi =
          std::min(static_cast<int>(keyframes_.size()) - 1, c + config_.submap_keyframes);
      for (int k = lo; k <= hi; ++k) {
        submap.InsertScan(keyframes_[k].features_body, keyframes_[k].T_odom_imu);
      }
      const Keyframe& kc = keyframes_[c];
      const Eigen::Isometry3d T_c_now_guess = (*best_pose_at(kc.t)).inverse() * *T_best_now;
      const Eigen::Isometry3d guess = kc.T_odom_imu * T_c_now_guess;
      const FeatureCloud query = Thinned(features_body);
      const ScanToMapResult coarse = coarse_registration_.Register(query, guess, submap);
      ScanToMapResult reg;
      if (coarse.success) reg = registration_.Register(query, coarse.T_world_imu, submap);
      last_outcome_ = Verify(reg, query, guess);
      if (last_outcome_ == LoopOutcome::kAccepted) {
        ++stats_.accepted;
        LoopConstraint lc;
        lc.t_a = kc.t;
        lc.t_b = t;
        lc.T_a_b = kc.T_odom_imu.inverse() * reg.T_world_imu;
        lc.sqrt_information.setZero();
        lc.sqrt_information.topLeftCorner<3, 3>().diagonal().setConstant(
            1.0 / config_.translation_sigma_m);
        lc.sqrt_information.bottomRightCorner<3, 3>().diagonal().setConstant(
            1.0 / DegToRad(config_.rotation_sigma_deg));
        lc.correction_m = (guess.inverse() * reg.T_world_imu).translation().norm();
        constraint = lc;
      } else {
        ++stats_.rejected;
      }
    }
  }
  if (path_m_ - last_keyframe_path_m_ >= config_.keyframe_spacing_m) {
    last_keyframe_path_m_ = path_m_;
    keyframes_.push_back({t, path_m_, T_odom_imu, Thinned(features_body)});
    ++stats_.keyframes;
  }
  return constraint;
}

int LoopCloser::FindCandidate(double t, const Eigen::Isometry3d& T_best_now,
                              const PoseAt& best_pose_at) const {
  int best = -1;
  double best_d2 = config_.search_radius_m * config_.search_radius_m;
  for (size_t k = 0; k < keyframes_.size(); ++k) {
    const Keyframe& kf = keyframes_[k];
    // Keyframes are in time order: the rest are too recent.
    if (t - kf.t < config_.min_age_s || path_m_ - kf.path_m < config_.min_path_m) break;
    const std::optional<Eigen::Isometry3d> T = best_pose_at(kf.t);
    if (!T) continue;
    const double d2 = (T->translation() - T_best_now.translation()).head<2>().squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = static_cast<int>(k);
    }
  }
  return best;
}

LoopOutcome LoopCloser::Verify(const ScanToMapResult& reg, const FeatureCloud& features,
                               const Eigen::Isometry3d& guess) const {
  if (!reg.success || !reg.converged) return LoopOutcome::kFailed;
  const int matched = reg.correspondences[0] + reg.correspondences[1] + reg.correspondences[2];
  const size_t total = features.size();
  if (total == 0 || matched < config_.min_matches ||
      matched < config_.min_match_fraction * static_cast<double>(total)) {
    return LoopOutcome::kFailed;
  }
  if (reg.degeneracy.degenerate ||
      reg.degeneracy.translation_eigenvalues.minCoeff() < std::pow(config_.min_sigma_m, -2)) {
    return LoopOutcome::kWeak;
  }
  const Eigen::Isometry3d d = guess.inverse() * reg.T_world_imu;
  if (reg.final_cost / matched > config_.max_mean_cost ||
      d.translation().norm() > config_.max_correction_m ||
      Eigen::AngleAxisd(d.rotation()).angle() > DegToRad(config_.max_correction_deg)) {
    return LoopOutcome::kInconsistent;
  }
  return LoopOutcome::kAccepted;
}

void LoopCloser::TransformOdometry(const Eigen::Isometry3d& T) {
  for (Keyframe& k : keyframes_) k.T_odom_imu = T * k.T_odom_imu;
  if (last_position_) last_position_ = T * *last_position_;
}

size_t LoopCloser::MemoryBytes() const {
  size_t bytes = keyframes_.capacity() * sizeof(Keyframe);
  for (const Keyframe& k : keyframes_) bytes += CloudBytes(k.features_body);
  return bytes;
}

}  // namespace galio
