// Data association of scan features with the local map, LOAM / LIO-SAM style.
//
// For a feature point p (body frame) under the pose guess T_world_imu, q = T p is looked up in
// the map class of the same kind, taking its k nearest neighbours (all within
// neighbor_radius_m, else no match):
//  - edge: the neighbours' covariance must be line-like, largest eigenvalue > line_eigen_ratio
//    times the second; the line is their centroid and principal direction;
//  - surface / ground: a least-squares plane through the neighbours (centroid and the
//    eigenvector of the smallest eigenvalue); every neighbour must lie within plane_fit_max_m
//    of it, and the spread within the plane must be two-dimensional (middle eigenvalue >
//    plane_min_spread_ratio times the smallest), because neighbours along one scan ring are
//    collinear and leave the normal undetermined about that line.
//  - pole (a narrow standing object's return, narrow_objects.h): the edge map's neighbours,
//    at least 3, must lie within pole_max_spread_m (RMS, horizontally) of their horizontal
//    centroid; the line is the vertical through it. A far pole's neighbours come from one
//    ring's sightings at about one height, whose principal direction runs across the pole, so
//    the object's known shape replaces the fit. The match fixes only the horizontal position:
//    a pole says nothing about height or tilt, the map's weak directions where the road is
//    all else in view.
// A match is rejected when q lies farther than max_point_distance_m from its line or plane.
// The matches keep the body-frame point, so any optimiser can put the same residual on its own
// pose block (see feature_residuals.h).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "estimator/mapping/feature_cloud.h"
#include "estimator/mapping/voxel_map.h"

namespace galio {

struct CorrespondenceConfig {
  int num_neighbors = 5;               // k of the neighbour search
  double neighbor_radius_m = 1.0;      // all k neighbours must lie this close to the point [m]
  double line_eigen_ratio = 3.0;       // edge: largest / second eigenvalue to accept a line
  double plane_fit_max_m = 0.2;        // plane: max neighbour distance from the fit [m]
  double plane_min_spread_ratio = 10;  // plane: middle / smallest eigenvalue to accept a plane
  double plane_min_aspect = 0.05;      // surface: middle / largest eigenvalue (not one ring) [-]
  double max_point_distance_m = 1.0;   // reject a point farther than this from its match [m]
  double sigma_edge_m = 0.05;          // point-to-line distance noise, 1 sigma [m]
  double sigma_surface_m = 0.05;       // point-to-plane distance noise, 1 sigma [m]
  double sigma_ground_m = 0.05;        // point-to-ground-plane distance noise, 1 sigma [m]
  double pole_max_spread_m = 0.5;      // pole: RMS horizontal spread of the neighbours [m]
  // Point-to-pole-axis noise: a return's bearing is quantised to the 0.2 deg firing columns,
  // 0.1-0.3 m across a pole 30-90 m away [m].
  double sigma_pole_m = 0.1;

  template <class V>
  void VisitParams(V& v) {
    v.Int("num_neighbors", &num_neighbors, "", 3, 20, "neighbours per feature point");
    v.Double("neighbor_radius_m", &neighbor_radius_m, "m", 0.05, 20,
             "all neighbours must be this close");
    v.Double("line_eigen_ratio", &line_eigen_ratio, "", 1, 1000,
             "edge: largest/second eigenvalue of the neighbours to accept a line");
    v.Double("plane_fit_max_m", &plane_fit_max_m, "m", 0.001, 5,
             "plane: max neighbour distance from the fitted plane");
    v.Double("plane_min_spread_ratio", &plane_min_spread_ratio, "", 1, 1e6,
             "plane: middle/smallest eigenvalue of the neighbours to accept a plane");
    v.Double("plane_min_aspect", &plane_min_aspect, "", 0, 1,
             "surface: middle/largest eigenvalue of the neighbours; rejects one ring's line");
    v.Double("max_point_distance_m", &max_point_distance_m, "m", 0.001, 20,
             "reject matches farther than this");
    v.Double("sigma_edge_m", &sigma_edge_m, "m", 1e-4, 10, "point-to-line noise sigma");
    v.Double("sigma_surface_m", &sigma_surface_m, "m", 1e-4, 10, "point-to-plane noise sigma");
    v.Double("sigma_ground_m", &sigma_ground_m, "m", 1e-4, 10, "point-to-ground noise sigma");
    v.Double("pole_max_spread_m", &pole_max_spread_m, "m", 0.01, 10,
             "pole: largest RMS horizontal spread of the neighbours");
    v.Double("sigma_pole_m", &sigma_pole_m, "m", 1e-4, 10, "point-to-pole-axis noise sigma");
  }
};

// A body-frame edge point matched to the world-frame line through line_point with
// unit direction.
struct LineMatch {
  Eigen::Vector3d point_body;
  Eigen::Vector3d line_point_world;
  Eigen::Vector3d direction_world;
  double weight;  // square-root information [1/m]
};

// A body-frame surface or ground point matched to the world-frame plane n . x + d = 0.
struct PlaneMatch {
  Eigen::Vector3d point_body;
  Eigen::Vector3d normal_world;  // unit
  double offset;                 // d [m]
  double weight;                 // square-root information [1/m]
  FeatureClass feature_class;    // kSurface or kGround
};

struct Correspondences {
  std::vector<LineMatch> lines;
  std::vector<PlaneMatch> planes;
  std::array<int, kFeatureClassCount> count{};  // matches by FeatureClass
  int Total() const { return static_cast<int>(lines.size() + planes.size()); }
};

class CorrespondenceFinder {
 public:
  // Throws ConfigError for a configuration outside its documented ranges, or when
  // neighbor_radius_m exceeds what the map it is used with allows (checked in Find()).
  explicit CorrespondenceFinder(const CorrespondenceConfig& config);

  const CorrespondenceConfig& config() const { return config_; }

  // Matches every feature of the scan at pose T_world_imu.
  Correspondences Find(const FeatureCloud& features_body, const Eigen::Isometry3d& T_world_imu,
                       const VoxelMap& map) const;

  // One point each; nullopt when rejected.
  std::optional<LineMatch> MatchEdge(const Eigen::Vector3d& point_body,
                                     const Eigen::Isometry3d& T_world_imu,
                                     const VoxelMap& map) const;
  std::optional<PlaneMatch> MatchPlane(FeatureClass c, const Eigen::Vector3d& point_body,
                                       const Eigen::Isometry3d& T_world_imu,
                                       const VoxelMap& map) const;
  std::optional<LineMatch> MatchPole(const Eigen::Vector3d& point_body,
                                     const Eigen::Isometry3d& T_world_imu,
                                     const VoxelMap& map) const;

  double SqrtInformation(FeatureClass c) const;

 private:
  CorrespondenceConfig config_;
};

}  // namespace galio
