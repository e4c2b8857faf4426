#include "estimator/registration/correspondences.h"

#include <cmath>
#include <string>

#include "common/config_check.h"
#include "estimator/registration/neighbor_fit.h"

namespace galio {
namespace {

constexpr int kMaxNeighbors = 20;  // the upper bound of num_neighbors in VisitParams
// Neighbours spread less than this (as a variance) across the line they lie on are collinear
// for any LiDAR, whatever the eigenvalue ratio says [m^2].
constexpr double kMinSpreadVariance = 1e-6;

}  // namespace

CorrespondenceFinder::CorrespondenceFinder(const CorrespondenceConfig& config) : config_(config) {
  CheckConfigRanges(config, "CorrespondenceConfig");
}

double CorrespondenceFinder::SqrtInformation(FeatureClass c) const {
  switch (c) {
    case FeatureClass::kEdge:
      return 1.0 / config_.sigma_edge_m;
    case FeatureClass::kSurface:
      return 1.0 / config_.sigma_surface_m;
    case FeatureClass::kGround:
      return 1.0 / config_.sigma_ground_m;
  }
  return 0.0;
}

std::optional<LineMatch> CorrespondenceFinder::MatchEdge(const Eigen::Vector3d& point_body,
                                                         const Eigen::Isometry3d& T_world_imu,
                                                         const VoxelMap& map) const {
  const int k = config_.num_neighbors;
  Eigen::Vector3d neighbors[kMaxNeighbors];
  double sq_dist[kMaxNeighbors];
  const Eigen::Vector3d q = T_world_imu * point_body;
  if (map.KNearest(FeatureClass::kEdge, q, k, config_.neighbor_radius_m, neighbors, sq_dist) < k) {
    return std::nullopt;
  }
  const NeighborFit s = FitLine(neighbors, k);
  if (!s.valid || !(s.eigenvalues[2] > config_.line_eigen_ratio * s.eigenvalues[1])) {
    return std::nullopt;
  }
  const Eigen::Vector3d& u = s.direction;
  const Eigen::Vector3d d = q - s.centroid;
  if ((d - u.dot(d) * u).norm() > config_.max_point_distance_m) return std::nullopt;
  return LineMatch{point_body, s.centroid, u, SqrtInformation(FeatureClass::kEdge)};
}

std::optional<LineMatch> CorrespondenceFinder::MatchPole(const Eigen::Vector3d& point_body,
                                                         const Eigen::Isometry3d& T_world_imu,
                                                         const VoxelMap& map) const {
  constexpr int kMinPoleNeighbors = 3;
  const int k = config_.num_neighbors;
  Eigen::Vector3d neighbors[kMaxNeighbors];
  double sq_dist[kMaxNeighbors];
  const Eigen::Vector3d q = T_world_imu * point_body;
  const int n =
      map.KNearest(FeatureClass::kEdge, q, k, config_.neighbor_radius_m, neighbors, sq_dist);
  if (n < kMinPoleNeighbors) return std::nullopt;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) centroid += neighbors[i].head<2>();
  centroid /= n;
  double spread_sq = 0;
  for (int i = 0; i < n; ++i) spread_sq += (neighbors[i].head<2>() - centroid).squaredNorm();
  if (spread_sq / n > config_.pole_max_spread_m * config_.pole_max_spread_m) return std::nullopt;
  if ((q.head<2>() - centroid).norm() > config_.max_point_distance_m) return std::nullopt;
  return LineMatch{point_body, Eigen::Vector3d(centroid.x(), centroid.y(), q.z()),
                   Eigen::Vector3d::UnitZ(), 1.0 / config_.sigma_pole_m};
}

std::optional<PlaneMatch> CorrespondenceFinder::MatchPlane(FeatureClass c,
                                                           const Eigen::Vector3d& point_body,
                                                           const Eigen::Isometry3d& T_world_imu,
                                                           const VoxelMap& map) const {
  const int k = config_.num_neighbors;
  Eigen::Vector3d neighbors[kMaxNeighbors];
  double sq_dist[kMaxNeighbors];
  const Eigen::Vector3d q = T_world_imu * point_body;
  if (map.KNearest(c, q, k, config_.neighbor_radius_m, neighbors, sq_dist) < k) {
    return std::nullopt;
  }
  const NeighborFit s = FitPlane(neighbors, k);
  if (!s.valid || !(s.eigenvalues[1] > config_.plane_min_spread_ratio * s.eigenvalues[0]) ||
      s.eigenvalues[1] < kMinSpreadVariance ||
      (c == FeatureClass::kSurface &&
       s.eigenvalues[1] < config_.plane_min_aspect * s.eigenvalues[2])) {
    return std::nullopt;
  }
  const Eigen::Vector3d& n = s.direction;
  const double offset = -n.dot(s.centroid);
  for (int i = 0; i < k; ++i) {
    if (std::abs(n.dot(neighbors[i]) + offset) > config_.plane_fit_max_m) return std::nullopt;
  }
  if (std::abs(n.dot(q) + offset) > config_.max_point_distance_m) return std::nullopt;
  return PlaneMatch{point_body, n, offset, SqrtInformation(c), c};
}

Correspondences CorrespondenceFinder::Find(const FeatureCloud& features_body,
                                           const Eigen::Isometry3d& T_world_imu,
                                           const VoxelMap& map) const {
  if (config_.neighbor_radius_m > map.config().max_query_radius_m) {
    throw ConfigError(
        "CorrespondenceConfig: neighbor_radius_m " + std::to_string(config_.neighbor_radius_m) +
        " exceeds the map's max_query_radius_m " + std::to_string(map.config().max_query_radius_m));
  }
  Correspondences out;
  out.lines.reserve(features_body.edges.size());
  out.planes.reserve(features_body.surfaces.size() + features_body.ground.size());
  for (const Eigen::Vector3d& p : features_body.edges) {
    if (auto m = MatchEdge(p, T_world_imu, map)) out.lines.push_back(*m);
  }
  for (const Eigen::Vector3d& p : features_body.poles) {
    if (auto m = MatchPole(p, T_world_imu, map)) out.lines.push_back(*m);
  }
  out.count[static_cast<int>(FeatureClass::kEdge)] = static_cast<int>(out.lines.size());
  for (FeatureClass c : {FeatureClass::kSurface, FeatureClass::kGround}) {
    const size_t before = out.planes.size();
    for (const Eigen::Vector3d& p : features_body.Of(c)) {
      if (auto m = MatchPlane(c, p, T_world_imu, map)) out.planes.push_back(*m);
    }
    out.count[static_cast<int>(c)] = static_cast<int>(out.planes.size() - before);
  }
  return out;
}

}  // namespace galio
