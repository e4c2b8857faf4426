// The analytic parts of a scene: terrain height, route length, moving-vehicle poses.
#include <algorithm>
#include <cmath>

#include "common/units.h"
#include "sim/scene.h"

namespace galio {
namespace {

double PathLength(const std::vector<Eigen::Vector2d>& pts, bool closed) {
  double len = 0;
  for (size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
  if (closed && pts.size() > 1) len += (pts.front() - pts.back()).norm();
  return len;
}

// Point and heading at arc length s along a polyline (s within [0, length]).
MoverPose AlongPolyline(const std::vector<Eigen::Vector2d>& pts, bool closed, double s) {
  const size_t n = pts.size();
  const size_t segments = closed ? n : n - 1;
  for (size_t i = 0; i < segments; ++i) {
    const Eigen::Vector2d& a = pts[i];
    const Eigen::Vector2d& b = pts[(i + 1) % n];
    const double len = (b - a).norm();
    if (s <= len || i + 1 == segments) {
      const double f = len > 0 ? std::min(1.0, std::max(0.0, s / len)) : 0.0;
      return {a + f * (b - a), std::atan2(b.y() - a.y(), b.x() - a.x())};
    }
    s -= len;
  }
  return {pts.front(), 0.0};
}

}  // namespace

double Terrain::Height(double x, double y) const {
  double z = grade.x() * x + grade.y() * y;
  for (const Wave& w : waves) {
    const double dir = DegToRad(w.direction_deg);
    const double s = x * std::cos(dir) + y * std::sin(dir);
    z += w.amplitude_m * std::sin(2.0 * M_PI * s / w.wavelength_m + w.phase_rad);
  }
  for (const SpeedBump& bump : bumps) {
    // Distance across the bump's centre line, limited to the segment's length.
    const Eigen::Vector2d ab = bump.b - bump.a;
    const double len2 = ab.squaredNorm();
    const Eigen::Vector2d p(x, y);
    const double f = len2 > 0 ? (p - bump.a).dot(ab) / len2 : 0.0;
    if (f < 0.0 || f > 1.0) continue;
    const double d = (p - (bump.a + f * ab)).norm();
    if (d < 0.5 * bump.width_m) {
      z += bump.height_m * 0.5 * (1.0 + std::cos(2.0 * M_PI * d / bump.width_m));
    }
  }
  return z;
}

double Route::Length() const { return PathLength(waypoints, closed); }

MoverPose AlongRoute(const Route& route, double s) {
  if (route.waypoints.size() < 2) return {Eigen::Vector2d::Zero(), 0.0};
  return AlongPolyline(route.waypoints, route.closed, std::clamp(s, 0.0, route.Length()));
}

MoverPose MoverPoseAt(const MovingVehicle& mover, double t) {
  if (mover.path.size() < 2)
    return {mover.path.empty() ? Eigen::Vector2d::Zero() : mover.path[0], 0};
  const double length = PathLength(mover.path, mover.closed);
  // Without a start time the mover has been driving forever (also before t = 0).
  const double driving_s = mover.start_time_s > 0 ? std::max(0.0, t - mover.start_time_s) : t;
  double s = mover.start_offset_m + mover.speed_mps * driving_s;
  if (mover.closed) {
    s = std::fmod(s, length);
    if (s < 0) s += length;
    return AlongPolyline(mover.path, true, s);
  }
  // Back and forth: a period of 2 * length, reversed heading on the way back.
  double phase = std::fmod(s, 2.0 * length);
  if (phase < 0) phase += 2.0 * length;
  if (phase <= length) return AlongPolyline(mover.path, false, phase);
  MoverPose p = AlongPolyline(mover.path, false, 2.0 * length - phase);
  p.yaw_rad += M_PI;
  return p;
}

}  // namespace galio
