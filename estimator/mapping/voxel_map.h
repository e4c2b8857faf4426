// The local feature map: world-frame edge, surface and ground points in a voxel hash.
//
// Each class has its own hash of cubic voxels; a voxel keeps at most max_points_per_voxel points
// and merges a new point closer than the class spacing to one it already holds into that one (a
// running mean of up to max_merge sightings), so inserting scan after scan of the same place
// keeps the density bounded and averages the range noise down, the role of the centroid
// voxel-grid filter LOAM applies to its map. RemoveFarFrom() drops voxels beyond keep_radius_m, so
// size and query cost stay bounded however long the drive.
//
// KNearest() is exact: it scans the query's own voxel, then only those neighbours whose nearest
// possible point could still beat the k-th point found so far (or lie within the radius).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "estimator/mapping/feature_cloud.h"
#include "estimator/mapping/voxel_grid.h"

namespace galio {

struct VoxelMapConfig {
  double voxel_size_m = 1.0;        // edge length of a voxel [m]
  int max_points_per_voxel = 20;    // points a voxel keeps; later points are dropped
  double edge_spacing_m = 0.1;      // minimum distance between edge points of a voxel [m]
  double surface_spacing_m = 0.2;   // same for surface points [m]
  double ground_spacing_m = 0.3;    // same for ground points [m]
  int max_merge = 16;               // a stored point averages up to this many sightings
  double max_query_radius_m = 1.0;  // largest radius KNearest() accepts [m]
  double keep_radius_m = 100.0;     // RemoveFarFrom() drops voxels farther than this [m]

  template <class V>
  void VisitParams(V& v) {
    v.Double("voxel_size_m", &voxel_size_m, "m", 0.05, 10, "voxel edge length");
    v.Int("max_points_per_voxel", &max_points_per_voxel, "", 1, 1000, "points kept per voxel");
    v.Double("edge_spacing_m", &edge_spacing_m, "m", 0, 5, "min spacing of edge points");
    v.Double("surface_spacing_m", &surface_spacing_m, "m", 0, 5, "min spacing of surface points");
    v.Double("ground_spacing_m", &ground_spacing_m, "m", 0, 5, "min spacing of ground points");
    v.Int("max_merge", &max_merge, "", 1, 255,
          "sightings averaged into one map point (1: keep the first)");
    v.Double("max_query_radius_m", &max_query_radius_m, "m", 0.05, 20,
             "largest neighbour search radius");
    v.Double("keep_radius_m", &keep_radius_m, "m", 1, 10000,
             "voxels farther than this from the vehicle are removed");
  }
};

class VoxelMap {
 public:
  // Throws ConfigError for a configuration outside its documented ranges.
  explicit VoxelMap(const VoxelMapConfig& config);

  const VoxelMapConfig& config() const { return config_; }

  // Adds world-frame points of one class, downsampled as described above. Returns how many
  // were kept. Throws std::runtime_error for a point beyond the key range (about 1e6 voxels
  // from the origin) or not finite.
  int Insert(FeatureClass c, const std::vector<Eigen::Vector3d>& points_world);
  // Adds a whole scan's body-frame features seen from pose T_world_imu.
  void InsertScan(const FeatureCloud& features_body, const Eigen::Isometry3d& T_world_imu);

  // Drops every voxel whose centre is farther than keep_radius_m from position_world.
  // Returns the number of points removed.
  size_t RemoveFarFrom(const Eigen::Vector3d& position_world);
  void Clear();
  // Moves every point by T (the world frame changed), re-hashing them.
  void Transform(const Eigen::Isometry3d& T);

  // The up to k points of class c nearest to query within radius_m (<= max_query_radius_m),
  // nearest first: writes points[0..n) and their squared distances, returns n. The arrays must
  // hold k entries.
  int KNearest(FeatureClass c, const Eigen::Vector3d& query, int k, double radius_m,
               Eigen::Vector3d* points, double* squared_distances) const;

  size_t NumPoints(FeatureClass c) const { return grids_[Index(c)].num_points(); }
  size_t NumPoints() const;
  size_t NumVoxels() const;
  // Heap bytes held by the hash tables and point arrays.
  size_t MemoryBytes() const;
  // A copy of all points of one class, in no particular order.
  std::vector<Eigen::Vector3d> Points(FeatureClass c) const;

 private:
  static int Index(FeatureClass c) { return static_cast<int>(c); }

  VoxelMapConfig config_;
  std::array<VoxelGrid, kFeatureClassCount> grids_;
  int reach_ = 1;  // voxel steps per axis a query of max_query_radius_m can need
};

}  // namespace galio
