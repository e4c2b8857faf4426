// Exact ray tests for the shapes the ray caster does not turn into triangles: canopy
// ellipsoids (rays partly pass through them), water polygons (a plane clipped by a polygon) and
// the boxes of moving vehicles (their pose changes with every call). A ray is o + t d; d need
// not be unit, t is in units of |d|.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace galio {

// Where a ray is inside an axis-aligned ellipsoid (centre c, semi-axes r): t in [*t0, *t1].
// Scaling space by 1/r turns it into the unit sphere, and t is unchanged by the scaling.
inline bool RayEllipsoid(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                         const Eigen::Vector3d& c, const Eigen::Vector3d& r, double* t0,
                         double* t1) {
  const Eigen::Vector3d os = (o - c).cwiseQuotient(r);
  const Eigen::Vector3d ds = d.cwiseQuotient(r);
  const double a = ds.squaredNorm();
  if (a <= 0.0) return false;
  const double b = os.dot(ds);
  const double q = os.squaredNorm() - 1.0;
  const double disc = b * b - a * q;
  if (disc <= 0.0) return false;
  // The form with copysign avoids cancellation when one root is near 0.
  const double h = -(b + std::copysign(std::sqrt(disc), b));
  double ta = h / a;
  double tb = h != 0.0 ? q / h : ta;
  if (ta > tb) std::swap(ta, tb);
  *t0 = ta;
  *t1 = tb;
  return true;
}

// Crossing-number test: works for any simple polygon, convex or not.
inline bool PointInPolygon(const std::vector<Eigen::Vector2d>& polygon, double x, double y) {
  bool inside = false;
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > y) != (b.y() > y) && x < a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) {
      inside = !inside;
    }
  }
  return inside;
}

// Ray against the box |p_i| <= half_i, in the box's own frame. On a hit in (tmin, tmax)
// returns the entry distance (or the exit distance when the origin is inside) and the outward
// normal of the face it crosses.
inline bool RayBoxLocal(const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                        const Eigen::Vector3f& half, float tmin, float tmax, float* t,
                        Eigen::Vector3f* normal) {
  float t_enter = -INFINITY, t_exit = INFINITY;
  int axis_enter = 0, axis_exit = 0;
  for (int i = 0; i < 3; ++i) {
    const float inv = 1.0f / d[i];  // +-inf for d[i] == 0: the slab test still holds
    float ta = (-half[i] - o[i]) * inv;
    float tb = (half[i] - o[i]) * inv;
    if (std::isnan(ta) || std::isnan(tb)) {
      // Parallel ray exactly on a slab plane: treat as inside the slab.
      if (std::abs(o[i]) <= half[i]) continue;
      return false;
    }
    if (ta > tb) std::swap(ta, tb);
    if (ta > t_enter) {
      t_enter = ta;
      axis_enter = i;
    }
    if (tb < t_exit) {
      t_exit = tb;
      axis_exit = i;
    }
  }
  if (t_enter > t_exit) return false;
  int axis;
  if (t_enter > tmin) {
    *t = t_enter;
    axis = axis_enter;
  } else {
    *t = t_exit;
    axis = axis_exit;
  }
  if (!(*t > tmin && *t < tmax)) return false;
  const Eigen::Vector3f p = o + *t * d;
  *normal = Eigen::Vector3f::Zero();
  (*normal)[axis] = p[axis] >= 0.0f ? 1.0f : -1.0f;
  return true;
}

}  // namespace galio
