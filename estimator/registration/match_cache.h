// Matches of one scan's features kept across the rounds of a registration.
//
// A feature is matched again only when the pose estimate has moved its world position by more
// than reuse_distance_m since it was last matched; otherwise its line or plane (or its lack
// of one) is kept. The neighbours of a point that moved a few centimetres along a surface
// define the same surface, so this saves most of the neighbour searches of the later rounds,
// and a round that re-matches nothing means the associations have settled.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "estimator/mapping/feature_cloud.h"
#include "estimator/mapping/voxel_map.h"
#include "estimator/registration/correspondences.h"

namespace galio {

class MatchCache {
 public:
  // The cloud must outlive the cache.
  explicit MatchCache(const FeatureCloud& features_body);

  // Re-matches the features that moved by more than reuse_distance_m under T_world_imu (all of
  // them on the first call). Returns how many were matched anew.
  int Update(const CorrespondenceFinder& finder, const Eigen::Isometry3d& T_world_imu,
             const VoxelMap& map, double reuse_distance_m);

  // The current matches: edges, then poles (as lines), then surfaces, then ground.
  Correspondences Collect() const;

 private:
  const FeatureCloud& features_;
  bool first_ = true;
  std::vector<Eigen::Vector3d> edge_matched_at_;  // world position at the last match [m]
  std::vector<std::optional<LineMatch>> edges_;
  std::vector<Eigen::Vector3d> pole_matched_at_;
  std::vector<std::optional<LineMatch>> poles_;
  std::vector<Eigen::Vector3d> plane_matched_at_[2];  // surface, ground
  std::vector<std::optional<PlaneMatch>> planes_[2];
  std::vector<size_t> pending_;         // scratch: features to match this round
  std::vector<Eigen::Vector3d> world_;  // scratch: their world positions [m]
};

}  // namespace galio
