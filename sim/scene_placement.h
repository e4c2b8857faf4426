// Stands objects on the terrain. Heights in a scene file are measured from the ground at the
// object's centre; the bottom is sunk to below the lowest ground under the footprint, so no gap
// opens under a long building on a slope.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "sim/scene.h"

namespace galio {

// A box with footprint centre `center_xy`, size [length, width, height] and yaw. Without
// `base_m` it stands on the ground; with it, its bottom is base_m above the ground at the
// centre (raised beams, or a negative base for a quay wall reaching below the surface).
Box PlaceBox(const Terrain& terrain, const std::string& kind, const Eigen::Vector2d& center_xy,
             const Eigen::Vector3d& size_lwh, double yaw_rad, Material material,
             std::optional<double> base_m);

// A vertical cylinder standing on the ground, height_m above the ground at its axis.
Cylinder PlaceCylinder(const Terrain& terrain, const std::string& kind,
                       const Eigen::Vector2d& base_xy, double radius_m, double height_m,
                       Material material);

// A tree; the trunk reaches the canopy centre, canopy_center_z_m above the ground.
Tree PlaceTree(const Terrain& terrain, const Eigen::Vector2d& base_xy, double trunk_radius_m,
               const Eigen::Vector3d& canopy_radii, double canopy_center_z_m,
               double mean_free_path_m);

}  // namespace galio
