#include "estimator/registration/match_cache.h"

namespace galio {
namespace {

constexpr FeatureClass kPlaneClasses[2] = {FeatureClass::kSurface, FeatureClass::kGround};

}  // namespace

MatchCache::MatchCache(const FeatureCloud& features_body) : features_(features_body) {
  edge_matched_at_.resize(features_.edges.size());
  edges_.resize(features_.edges.size());
  pole_matched_at_.resize(features_.poles.size());
  poles_.resize(features_.poles.size());
  for (int c = 0; c < 2; ++c) {
    const size_t n = features_.Of(kPlaneClasses[c]).size();
    plane_matched_at_[c].resize(n);
    planes_[c].resize(n);
  }
}

int MatchCache::Update(const CorrespondenceFinder& finder, const Eigen::Isometry3d& T_world_imu,
                       const VoxelMap& map, double reuse_distance_m) {
  const double reuse_sq = reuse_distance_m * reuse_distance_m;
  int matched = 0;
  for (FeatureClass c : kAllFeatureClasses) {
    const std::vector<Eigen::Vector3d>& points = features_.Of(c);
    const int p = c == FeatureClass::kEdge ? -1 : c == FeatureClass::kSurface ? 0 : 1;
    std::vector<Eigen::Vector3d>& matched_at = p < 0 ? edge_matched_at_ : plane_matched_at_[p];
    // The features to search, and where they are now.
    pending_.clear();
    world_.clear();
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d q = T_world_imu * points[i];
      if (!first_ && (q - matched_at[i]).squaredNorm() <= reuse_sq) continue;
      pending_.push_back(i);
      world_.push_back(q);
    }
    for (size_t j = 0; j < pending_.size(); ++j) {
      const size_t i = pending_[j];
      if (p < 0) {
        edges_[i] = finder.MatchEdge(points[i], T_world_imu, map);
      } else {
        planes_[p][i] = finder.MatchPlane(c, points[i], T_world_imu, map);
      }
      matched_at[i] = world_[j];
    }
    matched += static_cast<int>(pending_.size());
  }
  for (size_t i = 0; i < features_.poles.size(); ++i) {
    const Eigen::Vector3d q = T_world_imu * features_.poles[i];
    if (!first_ && (q - pole_matched_at_[i]).squaredNorm() <= reuse_sq) continue;
    poles_[i] = finder.MatchPole(features_.poles[i], T_world_imu, map);
    pole_matched_at_[i] = q;
    ++matched;
  }
  first_ = false;
  return matched;
}

Correspondences MatchCache::Collect() const {
  Correspondences out;
  for (const auto& m : edges_) {
    if (m) out.lines.push_back(*m);
  }
  for (const auto& m : poles_) {
    if (m) out.lines.push_back(*m);
  }
  out.count[static_cast<int>(FeatureClass::kEdge)] = static_cast<int>(out.lines.size());
  for (int c = 0; c < 2; ++c) {
    const size_t before = out.planes.size();
    for (const auto& m : planes_[c]) {
      if (m) out.planes.push_back(*m);
    }
    out.count[static_cast<int>(kPlaneClasses[c])] = static_cast<int>(out.planes.size() - before);
  }
  return out;
}

}  // namespace galio
