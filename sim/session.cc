#include "sim/session.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "common/params.h"
#include "sensor_models/random.h"

namespace galio {
namespace {

// The route's waypoints from arc length s on; a closed route goes round to s again.
std::vector<Eigen::Vector2d> RotatedWaypoints(const Route& route, double s) {
  const std::vector<Eigen::Vector2d>& w = route.waypoints;
  const size_t n = w.size();
  const size_t segments = route.closed ? n : n - 1;
  double at = 0;
  for (size_t i = 0; i < segments; ++i) {
    const Eigen::Vector2d& a = w[i];
    const Eigen::Vector2d& b = w[(i + 1) % n];
    const double length = (b - a).norm();
    if (s > at + length && i + 1 < segments) {
      at += length;
      continue;
    }
    const double f = length > 0 ? std::clamp((s - at) / length, 0.0, 1.0) : 0.0;
    std::vector<Eigen::Vector2d> out = {a + f * (b - a)};
    // The rest of the polyline after the start point, then (closed) round to before it.
    const size_t count = route.closed ? n : n - 1 - i;
    for (size_t k = 1; k <= count; ++k) {
      const Eigen::Vector2d& p = w[(i + k) % n];
      if ((p - out.back()).norm() > 1e-6) out.push_back(p);
    }
    if (route.closed && (out.back() - out.front()).norm() < 1e-6) out.pop_back();
    return out;
  }
  return w;
}

// Speed zones in the rotated route's arc length: shifted by -s, wrapped (closed) or clipped.
std::vector<SpeedZone> RotatedZones(const Route& route, double s) {
  const double length = route.Length();
  std::vector<SpeedZone> out;
  for (const SpeedZone& z : route.speed_zones) {
    double from = z.from_m - s, to = z.to_m - s;
    if (route.closed) {
      if (from < 0) from += length, to += length;
      if (to <= length) {
        out.push_back({from, to, z.speed_kmh});
      } else {
        out.push_back({from, length, z.speed_kmh});
        out.push_back({0, to - length, z.speed_kmh});
      }
    } else if (to > 0) {
      out.push_back({std::max(0.0, from), to, z.speed_kmh});
    }
  }
  return out;
}

double PolylineLength(const std::vector<Eigen::Vector2d>& p, bool closed) {
  double length = 0;
  for (size_t i = 0; i + 1 < p.size(); ++i) length += (p[i + 1] - p[i]).norm();
  if (closed && p.size() > 1) length += (p.front() - p.back()).norm();
  return length;
}

}  // namespace

uint64_t SceneSeed(const SessionConfig& session, uint64_t seed) {
  return session.scene_seed > 0 ? static_cast<uint64_t>(session.scene_seed) : seed;
}

Scene SessionScene(Scene scene, const SessionConfig& session, uint64_t seed) {
  Route& route = scene.route;
  if (session.route_start_m > 0) {
    const double length = route.Length();
    // An open route needs some road left to drive; a closed one may start anywhere on it.
    if (route.waypoints.size() < 2 || session.route_start_m >= length - (route.closed ? 0 : 1)) {
      throw ConfigError("sim.session.route_start_m = " + std::to_string(session.route_start_m) +
                        " m is beyond the route of scene '" + scene.name + "' (" +
                        std::to_string(length) + " m long)");
    }
    route.speed_zones = RotatedZones(route, session.route_start_m);
    route.waypoints = RotatedWaypoints(route, session.route_start_m);
  }
  if (session.shuffle_traffic) {
    std::mt19937_64 rng(StreamSeed(seed, "traffic"));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (MovingVehicle& m : scene.movers) {
      m.start_offset_m = unit(rng) * PolylineLength(m.path, m.closed);
      m.speed_mps *= 0.8 + 0.4 * unit(rng);
    }
  }
  return scene;
}

}  // namespace galio
