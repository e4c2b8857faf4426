#include "estimator/relocalization/relocalizer.h"

#include <algorithm>
#include <cmath>

#include "common/config_check.h"
#include "common/units.h"

namespace galio {
namespace {

const RelocalizationConfig& Checked(const RelocalizationConfig& c) {
  CheckConfigRanges(c, "RelocalizationConfig");
  return c;
}

Eigen::Matrix3d Yaw(double rad) {
  return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

const char* RelocalizationOutcomeName(RelocalizationOutcome o) {
  switch (o) {
    case RelocalizationOutcome::kFound:
      return "found";
    case RelocalizationOutcome::kNoCandidate:
      return "no_candidate";
    case RelocalizationOutcome::kUnverified:
      return "unverified";
    case RelocalizationOutcome::kAmbiguous:
      return "ambiguous";
  }
  return "unknown";
}

Relocalizer::Relocalizer(const std::vector<MapKeyframe>& keyframes,
                         const RelocalizationConfig& config)
    : keyframes_(keyframes),
      config_(Checked(config)),
      coarse_registration_(config.coarse_registration),
      registration_(config.registration) {
  descriptors_.reserve(keyframes.size());
  for (const MapKeyframe& k : keyframes) {
    descriptors_.push_back(
        DescribePlace(k.features_imu, Levelled(k.T_map_imu.rotation()), config.descriptor));
  }
}

RelocalizationResult Relocalizer::Relocalize(const FeatureCloud& features_imu,
                                             const Eigen::Matrix3d& R_gravity_imu,
                                             const std::optional<Eigen::Vector2d>& prior_xy) const {
  const Eigen::Matrix3d R_level_imu = Levelled(R_gravity_imu);
  const ScanContext query = DescribePlace(features_imu, R_level_imu, config_.descriptor);
  struct Candidate {
    double distance;
    int shift;
    int keyframe;
  };
  std::vector<Candidate> candidates;
  const double r2 = config_.prior_radius_m * config_.prior_radius_m;
  for (size_t k = 0; k < keyframes_.size(); ++k) {
    if (prior_xy &&
        (keyframes_[k].T_map_imu.translation().head<2>() - *prior_xy).squaredNorm() > r2) {
      continue;
    }
    const auto [distance, shift] = PlaceDistance(query, descriptors_[k]);
    if (distance <= config_.max_descriptor_distance) {
      candidates.push_back({distance, shift, static_cast<int>(k)});
    }
  }
  RelocalizationResult result;
  if (candidates.empty()) return result;
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.distance < b.distance; });
  // Neighbouring keyframes look alike: one candidate per stretch of road, the best of it.
  std::vector<Candidate> distinct;
  for (const Candidate& c : candidates) {
    const Eigen::Vector3d p = keyframes_[c.keyframe].T_map_imu.translation();
    bool near_taken = false;
    for (const Candidate& d : distinct) {
      near_taken = near_taken || (keyframes_[d.keyframe].T_map_imu.translation() - p).norm() <
                                     config_.ambiguity_m;
    }
    if (!near_taken) distinct.push_back(c);
    if (static_cast<int>(distinct.size()) == config_.candidates) break;
  }
  FeatureCloud thinned;
  thinned.edges = features_imu.edges;
  thinned.surfaces = ThinEvenly(features_imu.surfaces, config_.max_query_surfaces);
  thinned.ground = ThinEvenly(features_imu.ground, config_.max_query_ground);
  result.outcome = RelocalizationOutcome::kUnverified;
  result.descriptor_distance = distinct.front().distance;
  std::vector<Verified> verified;
  for (const Candidate& c : distinct) {
    ++result.candidates;
    if (auto v = TryCandidate(
            c.keyframe, c.shift, c.distance, thinned, R_level_imu,
            prior_xy ? config_.min_match_fraction_with_prior : config_.min_match_fraction)) {
      verified.push_back(*v);
    }
  }
  result.verified = static_cast<int>(verified.size());
  if (verified.empty()) return result;
  std::sort(verified.begin(), verified.end(), [](const Verified& a, const Verified& b) {
    return a.match_fraction != b.match_fraction ? a.match_fraction > b.match_fraction
                                                : a.mean_cost < b.mean_cost;
  });
  for (const Verified& v : verified) {
    result.places.push_back({v.T_map_imu, v.mean_cost, v.match_fraction});
  }
  if (HasRival(verified, prior_xy)) {
    result.outcome = RelocalizationOutcome::kAmbiguous;
    return result;
  }
  const Verified& best = verified.front();
  result.outcome = RelocalizationOutcome::kFound;
  result.T_map_imu = best.T_map_imu;
  result.keyframe = best.keyframe;
  result.descriptor_distance = best.descriptor_distance;
  result.mean_cost = best.mean_cost;
  result.match_fraction = best.match_fraction;
  return result;
}

bool Relocalizer::HasRival(const std::vector<Verified>& verified,
                           const std::optional<Eigen::Vector2d>& prior_xy) const {
  const Verified& best = verified.front();
  auto from_prior = [&](const Verified& v) {
    return (v.T_map_imu.translation().head<2>() - *prior_xy).norm();
  };
  for (size_t i = 1; i < verified.size(); ++i) {
    if (prior_xy && from_prior(verified[i]) - from_prior(best) > config_.prior_rival_margin_m) {
      continue;
    }
    if ((verified[i].T_map_imu.translation() - best.T_map_imu.translation()).norm() >
            config_.ambiguity_m &&
        verified[i].match_fraction >= best.match_fraction - config_.rival_margin) {
      return true;
    }
  }
  return false;
}

std::vector<int> Relocalizer::SubmapKeyframes(int keyframe) const {
  const Eigen::Vector3d centre = keyframes_[keyframe].T_map_imu.translation();
  std::vector<std::pair<double, int>> near;
  for (size_t k = 0; k < keyframes_.size(); ++k) {
    const double d = (keyframes_[k].T_map_imu.translation() - centre).norm();
    if (d <= config_.submap_radius_m) near.push_back({d, static_cast<int>(k)});
  }
  std::sort(near.begin(), near.end());
  std::vector<int> taken;
  const size_t most = 2 * static_cast<size_t>(config_.submap_keyframes) + 1;
  for (const auto& [d, k] : near) {
    if (taken.size() == most) break;
    const Eigen::Vector3d p = keyframes_[k].T_map_imu.translation();
    bool crowded = false;
    for (int t : taken) {
      crowded =
          crowded || (keyframes_[t].T_map_imu.translation() - p).norm() < config_.submap_spacing_m;
    }
    if (!crowded) taken.push_back(k);
  }
  return taken;
}

std::optional<Relocalizer::Verified> Relocalizer::TryCandidate(int keyframe, int shift,
                                                               double descriptor_distance,
                                                               const FeatureCloud& query,
                                                               const Eigen::Matrix3d& R_level_imu,
                                                               double min_match_fraction) const {
  const MapKeyframe& kc = keyframes_[keyframe];
  VoxelMap submap(config_.submap);
  for (int k : SubmapKeyframes(keyframe)) {
    submap.InsertScan(keyframes_[k].features_imu, keyframes_[k].T_map_imu);
  }
  // Column j of the query is column j + shift of the keyframe: the query's heading is the
  // keyframe's plus shift sectors.
  const double heading =
      Heading(kc.T_map_imu.rotation()) + 2.0 * M_PI * shift / config_.descriptor.sectors;
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.linear() = Yaw(heading) * R_level_imu;
  guess.translation() = kc.T_map_imu.translation();
  const ScanToMapResult coarse = coarse_registration_.Register(query, guess, submap);
  if (!coarse.success) return std::nullopt;
  const ScanToMapResult reg = registration_.Register(query, coarse.T_world_imu, submap);
  if (!reg.success || !reg.converged) return std::nullopt;
  const int matched = reg.correspondences[0] + reg.correspondences[1] + reg.correspondences[2];
  if (matched < config_.min_matches ||
      matched < min_match_fraction * static_cast<double>(query.size())) {
    return std::nullopt;
  }
  if (reg.degeneracy.degenerate ||
      reg.degeneracy.translation_eigenvalues.minCoeff() < std::pow(config_.min_sigma_m, -2)) {
    return std::nullopt;
  }
  const double mean_cost = reg.final_cost / matched;
  const Eigen::Isometry3d d = guess.inverse() * reg.T_world_imu;
  if (mean_cost > config_.max_mean_cost || d.translation().norm() > config_.max_correction_m ||
      Eigen::AngleAxisd(d.rotation()).angle() > DegToRad(config_.max_correction_deg)) {
    return std::nullopt;
  }
  return Verified{reg.T_world_imu, mean_cost,
                  matched / static_cast<double>(std::max<size_t>(1, query.size())), keyframe,
                  descriptor_distance};
}

}  // namespace galio
