// Horizontal clearance between a path (the ego route, a mover's path) and scene objects, for
// the loader's checks that nothing stands where a vehicle drives.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/scene.h"

namespace galio {

// Exact 2-D distances from a polyline to points, discs and oriented rectangles.
class PolylineDistance {
 public:
  PolylineDistance(std::vector<Eigen::Vector2d> points, bool closed);

  double ToPoint(const Eigen::Vector2d& p) const;
  // Distance to a disc's edge (0 when the path crosses the disc).
  double ToDisc(const Eigen::Vector2d& center, double radius) const;
  // Distance to a rectangle with half extents `half` along its axes, rotated by yaw about z.
  double ToRect(const Eigen::Vector2d& center, const Eigen::Vector2d& half, double yaw_rad) const;

 private:
  std::vector<Eigen::Vector2d> points_;
  bool closed_;
};

// Horizontal radius of the part of a tree's canopy that lies below `height_m` above its base
// (a disc bounding that part of the ellipsoid; 0 if the canopy is entirely higher).
double CanopyRadiusBelow(const Tree& tree, double height_m);

// Clearance of each kind of static object from a path. A tree counts with its trunk and with
// the part of its canopy below `canopy_free_height_m` (higher branches may overhang a road).
double BoxClearance(const Box& box, const PolylineDistance& path);
double CylinderClearance(const Cylinder& cylinder, const PolylineDistance& path);
double TreeClearance(const Tree& tree, const PolylineDistance& path, double canopy_free_height_m);

}  // namespace galio
