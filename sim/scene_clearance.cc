#include "sim/scene_clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace galio {
namespace {

double PointSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double f = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + f * ab)).norm();
}

// Distance from p to the axis-aligned box [-half, half].
double PointBox(const Eigen::Vector2d& p, const Eigen::Vector2d& half) {
  return (p.cwiseAbs() - half).cwiseMax(0.0).norm();
}

// Whether segment a-b meets the axis-aligned box [-half, half] (slab clipping).
bool SegmentHitsBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    const Eigen::Vector2d& half) {
  double t0 = 0, t1 = 1;
  const Eigen::Vector2d d = b - a;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (std::abs(a[k]) > half[k]) return false;
      continue;
    }
    double ta = (-half[k] - a[k]) / d[k];
    double tb = (half[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// For a segment that misses a convex box, the closest pair involves an endpoint of the
// segment or a corner of the box.
double SegmentBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& half) {
  if (SegmentHitsBox(a, b, half)) return 0.0;
  double d = std::min(PointBox(a, half), PointBox(b, half));
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      d = std::min(d, PointSegment(Eigen::Vector2d(sx * half.x(), sy * half.y()), a, b));
    }
  }
  return d;
}

}  // namespace

PolylineDistance::PolylineDistance(std::vector<Eigen::Vector2d> points, bool closed)
    : points_(std::move(points)), closed_(closed && points_.size() > 2) {}

double PolylineDistance::ToPoint(const Eigen::Vector2d& p) const {
  if (points_.empty()) return std::numeric_limits<double>::infinity();
  if (points_.size() == 1) return (p - points_[0]).norm();
  double d = std::numeric_limits<double>::infinity();
  const size_t n = points_.size();
  const size_t segments = closed_ ? n : n - 1;
  for (size_t i = 0; i < segments; ++i) {
    d = std::min(d, PointSegment(p, points_[i], points_[(i + 1) % n]));
  }
  return d;
}

double PolylineDistance::ToDisc(const Eigen::Vector2d& center, double radius) const {
  return std::max(0.0, ToPoint(center) - radius);
}

double PolylineDistance::ToRect(const Eigen::Vector2d& center, const Eigen::Vector2d& half,
                                double yaw_rad) const {
  if (points_.empty()) return std::numeric_limits<double>::infinity();
  // Work in the rectangle's frame, where it is axis-aligned.
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  auto local = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - center;
    return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  };
  if (points_.size() == 1) return PointBox(local(points_[0]), half);
  const double reach = half.norm();
  double best = std::numeric_limits<double>::infinity();
  const size_t n = points_.size();
  const size_t segments = closed_ ? n : n - 1;
  for (size_t i = 0; i < segments; ++i) {
    const Eigen::Vector2d& a = points_[i];
    const Eigen::Vector2d& b = points_[(i + 1) % n];
    // The bounding circle rules out most segments cheaply.
    if (PointSegment(center, a, b) - reach >= best) continue;
    best = std::min(best, SegmentBox(local(a), local(b), half));
  }
  return best;
}

double CanopyRadiusBelow(const Tree& tree, double height_m) {
  const double rz = tree.canopy_radii.z();
  const double r = std::max(tree.canopy_radii.x(), tree.canopy_radii.y());
  const double above = tree.canopy_center_z_m - height_m;  // centre above the limit
  if (above >= rz) return 0.0;
  if (above <= 0) return r;
  return r * std::sqrt(1.0 - (above / rz) * (above / rz));
}

double BoxClearance(const Box& box, const PolylineDistance& path) {
  return path.ToRect(box.center.head<2>(), 0.5 * box.size.head<2>(), box.yaw_rad);
}

double CylinderClearance(const Cylinder& cylinder, const PolylineDistance& path) {
  return path.ToDisc(cylinder.base.head<2>(), cylinder.radius_m);
}

double TreeClearance(const Tree& tree, const PolylineDistance& path, double canopy_free_height_m) {
  const double canopy = CanopyRadiusBelow(tree, canopy_free_height_m);
  return path.ToDisc(tree.base.head<2>(), std::max(tree.trunk_radius_m, canopy));
}

}  // namespace galio
