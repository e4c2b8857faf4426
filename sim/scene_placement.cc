#include "sim/scene_placement.h"

#include <algorithm>
#include <cmath>

namespace galio {
namespace {

// How far a box sinks below the lowest ground under it [m]: hides the seam on a mesh that
// samples the terrain at cell_m (chords fall up to a few cm below the analytic surface).
constexpr double kBoxSinkM = 0.3;
constexpr double kPoleSinkM = 0.1;

// Lowest ground over a 5 x 5 grid spanning a rectangle (waves can dip between its corners).
double LowestGround(const Terrain& terrain, const Eigen::Vector2d& center,
                    const Eigen::Vector2d& half, double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  double low = terrain.Height(center.x(), center.y());
  for (int i = -2; i <= 2; ++i) {
    for (int j = -2; j <= 2; ++j) {
      const double u = 0.5 * i * half.x(), v = 0.5 * j * half.y();
      low = std::min(low, terrain.Height(center.x() + c * u - s * v, center.y() + s * u + c * v));
    }
  }
  return low;
}

}  // namespace

Box PlaceBox(const Terrain& terrain, const std::string& kind, const Eigen::Vector2d& center_xy,
             const Eigen::Vector3d& size_lwh, double yaw_rad, Material material,
             std::optional<double> base_m) {
  const double ground = terrain.Height(center_xy.x(), center_xy.y());
  double bottom = 0, top = 0;
  if (base_m) {
    bottom = ground + *base_m;
    top = bottom + size_lwh.z();
  } else {
    bottom = LowestGround(terrain, center_xy, 0.5 * size_lwh.head<2>(), yaw_rad) - kBoxSinkM;
    top = ground + size_lwh.z();
  }
  Box box;
  box.kind = kind;
  box.center = Eigen::Vector3d(center_xy.x(), center_xy.y(), 0.5 * (bottom + top));
  box.size = Eigen::Vector3d(size_lwh.x(), size_lwh.y(), top - bottom);
  box.yaw_rad = yaw_rad;
  box.material = material;
  return box;
}

Cylinder PlaceCylinder(const Terrain& terrain, const std::string& kind,
                       const Eigen::Vector2d& base_xy, double radius_m, double height_m,
                       Material material) {
  const double ground = terrain.Height(base_xy.x(), base_xy.y());
  const double bottom =
      LowestGround(terrain, base_xy, Eigen::Vector2d(radius_m, radius_m), 0.0) - kPoleSinkM;
  Cylinder cylinder;
  cylinder.kind = kind;
  cylinder.base = Eigen::Vector3d(base_xy.x(), base_xy.y(), bottom);
  cylinder.radius_m = radius_m;
  cylinder.height_m = ground + height_m - bottom;
  cylinder.material = material;
  return cylinder;
}

Tree PlaceTree(const Terrain& terrain, const Eigen::Vector2d& base_xy, double trunk_radius_m,
               const Eigen::Vector3d& canopy_radii, double canopy_center_z_m,
               double mean_free_path_m) {
  Tree tree;
  tree.base = Eigen::Vector3d(base_xy.x(), base_xy.y(), terrain.Height(base_xy.x(), base_xy.y()));
  tree.trunk_radius_m = trunk_radius_m;
  tree.trunk_height_m = canopy_center_z_m;
  tree.canopy_radii = canopy_radii;
  tree.canopy_center_z_m = canopy_center_z_m;
  tree.mean_free_path_m = mean_free_path_m;
  return tree;
}

}  // namespace galio
