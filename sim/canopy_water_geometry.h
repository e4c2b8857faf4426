// Embree user geometries for the two kinds of surface the ray caster treats analytically
// inside Embree's traversal: tree canopies, which a ray enters and leaves again unless it
// meets a leaf on the way, and water, a level plane clipped by a polygon. Embree finds the
// candidates from their bounding boxes; the callbacks do the exact math.
#pragma once

#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace galio {

struct CanopyShape {
  Eigen::Vector3d centre;
  Eigen::Vector3d radii;    // semi-axes [m]
  double mean_free_path_m;  // mean path inside the canopy before a leaf [m]
};

struct WaterShape {
  std::vector<Eigen::Vector2d> polygon;
  double level_m;
  Eigen::Vector2d min_xy, max_xy;  // bounds of the polygon
};

// The context every Cast traversal carries, so the canopy callback can reach the ray's key:
// a ray's id is its index into `keys` (nullptr: the index itself is the key).
struct CastContext {
  RTCIntersectContext base;  // first member: Embree passes &base to the callbacks
  const uint64_t* keys;
};

// Free path [m] a ray with this key travels inside canopy `tree` before it meets a leaf:
// Exponential(mean_free_path_m), independent between trees and between keys.
double FoliageFreePath(uint64_t key, uint32_t tree, double mean_free_path_m);

// A leaf's normal for a foliage hit: random direction from (key, tree), turned towards the ray
// origin. Unit, world frame.
Eigen::Vector3f FoliageNormal(uint64_t key, uint32_t tree, const Eigen::Vector3f& direction);

// Canopy geometry: intersections need a CastContext (foliage hit at entry + free path when
// that is before the exit); occlusion treats a canopy as opaque. `canopies` must outlive it.
RTCGeometry NewCanopyGeometry(RTCDevice device, const std::vector<CanopyShape>* canopies);

// Water geometry: a hit where the ray crosses the level inside the polygon; it never occludes.
// `water` must outlive it.
RTCGeometry NewWaterGeometry(RTCDevice device, const std::vector<WaterShape>* water);

}  // namespace galio
