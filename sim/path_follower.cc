// Reference path (route with rounded corners and its speed profile) and the pure-pursuit and
// speed controllers that follow it.
#include "sim/path_follower.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/units.h"

namespace galio {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// One piece of the rounded route: a straight line (curvature 0) or a circular arc.
struct Piece {
  Eigen::Vector2d start;
  double heading;    // at the start [rad]
  double curvature;  // [1/m]
  double length;     // [m]

  ReferencePath::Sample At(double s) const {
    ReferencePath::Sample out;
    out.heading = heading + curvature * s;
    out.curvature = curvature;
    if (std::abs(curvature) < 1e-12) {
      out.p = start + s * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    } else {
      // Exact arc: chord of the turned angle.
      const double r = 1.0 / curvature;
      out.p = start + r * Eigen::Vector2d(std::sin(out.heading) - std::sin(heading),
                                          std::cos(heading) - std::cos(out.heading));
    }
    return out;
  }
};

// Straight segments joined by tangent arcs. The arc radius is the preferred radius, reduced so
// that the arc keeps within max_corner_cut of the corner, but not below the turning radius
// (that wins: a car cannot turn tighter), and limited so that neighbouring arcs do not overlap.
std::vector<Piece> RoundCorners(std::vector<Eigen::Vector2d> pts, bool closed,
                                const PathFollowerConfig& c) {
  if (closed && pts.size() > 1 && (pts.front() - pts.back()).norm() > 1e-6) pts.push_back(pts[0]);
  std::vector<Eigen::Vector2d> clean;
  for (const Eigen::Vector2d& p : pts) {
    if (clean.empty() || (p - clean.back()).norm() > 1e-3) clean.push_back(p);
  }
  if (clean.size() < 2) throw std::runtime_error("route needs at least two distinct waypoints");
  const size_t n = clean.size();
  std::vector<double> tangent(n, 0.0), radius(n, 0.0), turn(n, 0.0);
  for (size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector2d din = (clean[i] - clean[i - 1]).normalized();
    const Eigen::Vector2d dout = (clean[i + 1] - clean[i]).normalized();
    turn[i] = std::atan2(Cross(din, dout), din.dot(dout));
    const double half = 0.5 * std::abs(turn[i]);
    if (half < 1e-6) continue;
    double r = std::min(c.corner_radius_m, c.max_corner_cut_m / (1.0 - std::cos(half)));
    r = std::max(r, c.min_turn_radius_m);
    const double room =
        0.5 * std::min((clean[i] - clean[i - 1]).norm(), (clean[i + 1] - clean[i]).norm());
    tangent[i] = std::min(r * std::tan(half), room);
    radius[i] = tangent[i] / std::tan(half);
  }
  std::vector<Piece> pieces;
  Eigen::Vector2d cursor = clean[0];
  for (size_t i = 1; i < n; ++i) {
    const Eigen::Vector2d d = (clean[i] - clean[i - 1]).normalized();
    const double heading = std::atan2(d.y(), d.x());
    const Eigen::Vector2d line_end = clean[i] - tangent[i] * d;
    const double len = (line_end - cursor).norm();
    if (len > 1e-9) pieces.push_back({cursor, heading, 0.0, len});
    cursor = line_end;
    if (radius[i] > 0) {
      const double k = (turn[i] > 0 ? 1.0 : -1.0) / radius[i];
      pieces.push_back({cursor, heading, k, std::abs(turn[i]) * radius[i]});
      cursor = pieces.back().At(pieces.back().length).p;
    }
  }
  return pieces;
}

// Curvature of the arc from `rear` (heading `heading`) through `target`: the pure-pursuit law.
double PursuitCurvature(const Eigen::Vector2d& rear, double heading,
                        const Eigen::Vector2d& target) {
  const Eigen::Vector2d d = target - rear;
  const double x = std::cos(heading) * d.x() + std::sin(heading) * d.y();
  const double y = -std::sin(heading) * d.x() + std::cos(heading) * d.y();
  return 2.0 * y / std::max(x * x + y * y, 1e-6);
}

// Moving average of a polyline's points over 2 half + 1 samples, shrunk near the ends so that
// the end points stay where they are. Points on a straight line stay on it.
std::vector<Eigen::Vector2d> MovingAverage(const std::vector<Eigen::Vector2d>& p, int half) {
  const int n = static_cast<int>(p.size());
  std::vector<Eigen::Vector2d> out(p.size());
  for (int i = 0; i < n; ++i) {
    const int h = std::min({half, i, n - 1 - i});
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int j = i - h; j <= i + h; ++j) sum += p[j];
    out[i] = sum / (2 * h + 1);
  }
  return out;
}

// Points every `step` [m] of arc length along a polyline, the last one at its end.
std::vector<Eigen::Vector2d> Resample(const std::vector<Eigen::Vector2d>& p, double step) {
  std::vector<double> s(p.size(), 0.0);
  for (size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  const int n = std::max(2, static_cast<int>(std::ceil(s.back() / step)) + 1);
  const double ds = s.back() / (n - 1);
  std::vector<Eigen::Vector2d> out;
  size_t k = 0;
  for (int i = 0; i < n; ++i) {
    const double si = std::min(s.back(), i * ds);
    while (k + 2 < p.size() && si > s[k + 1]) ++k;
    const double len = s[k + 1] - s[k];
    const double f = len > 0 ? std::clamp((si - s[k]) / len, 0.0, 1.0) : 0.0;
    out.push_back((1 - f) * p[k] + f * p[k + 1]);
  }
  return out;
}

// Distance from p to segment i of the route (i to i + 1, wrapping for the closing segment).
double SegmentDistance(const std::vector<Eigen::Vector2d>& w, size_t i, const Eigen::Vector2d& p) {
  const Eigen::Vector2d a = w[i], ab = w[(i + 1) % w.size()] - a;
  const double f = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (a + f * ab - p).norm();
}

size_t SegmentCount(const Route& route) {
  const size_t n = route.waypoints.size();
  return n == 0 ? 0 : (route.closed ? n : n - 1);
}

}  // namespace

ReferencePath::ReferencePath(const Route& route, double cruise_mps, const PathFollowerConfig& c) {
  // Rounded corners, sampled finely, eased by two moving averages (a triangular kernel: the
  // curvature then ramps linearly, like a clothoid), and resampled at equal arc lengths.
  const std::vector<Piece> pieces = RoundCorners(route.waypoints, route.closed, c);
  constexpr double kFine = 0.05;  // [m]
  std::vector<Eigen::Vector2d> fine;
  for (const Piece& piece : pieces) {
    const int m = std::max(1, static_cast<int>(std::ceil(piece.length / kFine)));
    for (int j = fine.empty() ? 0 : 1; j <= m; ++j)
      fine.push_back(piece.At(piece.length * j / m).p);
  }
  const int half = static_cast<int>(std::round(0.5 * c.corner_smoothing_m / kFine));
  fine = MovingAverage(MovingAverage(fine, half), half);
  const std::vector<Eigen::Vector2d> p = Resample(fine, 0.25);
  const int n = static_cast<int>(p.size());
  step_ = 0.0;
  for (int i = 1; i < n; ++i) step_ += (p[i] - p[i - 1]).norm();
  step_ /= (n - 1);
  samples_.resize(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d d = p[std::min(i + 1, n - 1)] - p[std::max(i - 1, 0)];
    samples_[i].p = p[i];
    samples_[i].heading = std::atan2(d.y(), d.x());
  }
  for (int i = 0; i < n; ++i) {
    const int a = std::max(i - 1, 0), b = std::min(i + 1, n - 1);
    samples_[i].curvature =
        std::remainder(samples_[b].heading - samples_[a].heading, 2.0 * M_PI) / ((b - a) * step_);
  }

  // Speed profile: cruise, capped by the lateral limit in curves, and reachable by braking at
  // decel_plan from every point on (a backward pass from rest at the end).
  speed_.resize(n);
  for (int i = 0; i < n; ++i) {
    const double k_abs = std::abs(samples_[i].curvature);
    speed_[i] = k_abs > 1e-9 ? std::min(cruise_mps, std::sqrt(c.lateral_accel_max_mps2 / k_abs))
                             : cruise_mps;
    for (const SpeedZone& z : route.speed_zones) {
      const double s = step_ * static_cast<double>(i);
      if (s >= z.from_m && s <= z.to_m) speed_[i] = std::min(speed_[i], z.speed_kmh / 3.6);
    }
  }
  speed_[n - 1] = 0;
  for (int i = n - 2; i >= 0; --i) {
    speed_[i] = std::min(
        speed_[i], std::sqrt(speed_[i + 1] * speed_[i + 1] + 2.0 * c.decel_plan_mps2 * step_));
  }
}

ReferencePath::Sample ReferencePath::At(double s) const {
  const double len = length();
  if (s <= 0 || s >= len) {
    Sample out = s <= 0 ? samples_.front() : samples_.back();
    const double ds = s <= 0 ? s : s - len;
    out.p += ds * Eigen::Vector2d(std::cos(out.heading), std::sin(out.heading));
    out.curvature = 0;
    return out;
  }
  const size_t i = std::min(samples_.size() - 2, static_cast<size_t>(s / step_));
  const double f = s / step_ - static_cast<double>(i);
  Sample out = samples_[i];
  out.p = (1 - f) * samples_[i].p + f * samples_[i + 1].p;
  const double dh = std::remainder(samples_[i + 1].heading - samples_[i].heading, 2.0 * M_PI);
  out.heading = samples_[i].heading + f * dh;
  return out;
}

double ReferencePath::Project(const Eigen::Vector2d& p, double s_lo, double s_hi) const {
  const long last = static_cast<long>(samples_.size()) - 2;
  const long lo = std::clamp(static_cast<long>(std::floor(s_lo / step_)), 0L, last);
  const long hi = std::clamp(static_cast<long>(std::ceil(s_hi / step_)), lo, last);
  double best_d2 = 1e300, best_s = lo * step_;
  for (long i = lo; i <= hi; ++i) {
    const Eigen::Vector2d a = samples_[i].p, ab = samples_[i + 1].p - a;
    const double f = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    const double d2 = (a + f * ab - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = (static_cast<double>(i) + f) * step_;
    }
  }
  return best_s;
}

double ReferencePath::Speed(double s) const {
  if (s <= 0) return speed_.front();
  if (s >= length()) return 0.0;
  const size_t i = std::min(speed_.size() - 2, static_cast<size_t>(s / step_));
  const double f = s / step_ - static_cast<double>(i);
  return (1 - f) * speed_[i] + f * speed_[i + 1];
}

double DistanceToRoute(const Route& route, const Eigen::Vector2d& p) {
  const auto& w = route.waypoints;
  if (w.empty()) return 1e300;
  double best = (p - w[0]).norm();
  const size_t segments = SegmentCount(route);
  for (size_t i = 0; i < segments; ++i) best = std::min(best, SegmentDistance(w, i, p));
  return best;
}

bool RouteProximity::Within(const Eigen::Vector2d& p, double distance_m) {
  const auto& w = route_.waypoints;
  const size_t segments = SegmentCount(route_);
  if (segments == 0) return DistanceToRoute(route_, p) <= distance_m;
  // The window reaches further ahead than back: the car moves forward along the route. Any
  // segment's distance bounds the true (minimum) distance from above.
  constexpr long kBack = 3, kAhead = 8;
  const long n = static_cast<long>(segments);
  double best = 1e300;
  size_t best_i = last_;
  for (long k = -kBack; k <= kAhead; ++k) {
    long i = static_cast<long>(last_) + k;
    if (route_.closed) {
      i = ((i % n) + n) % n;
    } else if (i < 0 || i >= n) {
      continue;
    }
    const double d = SegmentDistance(w, static_cast<size_t>(i), p);
    if (d < best) {
      best = d;
      best_i = static_cast<size_t>(i);
    }
  }
  last_ = best_i;
  if (best <= distance_m) return true;
  // Far from the window: decide on the whole route, and resume from its nearest segment.
  best = (p - w[0]).norm();
  for (size_t i = 0; i < segments; ++i) {
    const double d = SegmentDistance(w, i, p);
    if (d < best) {
      best = d;
      last_ = i;
    }
  }
  return best <= distance_m;
}

PathFollower::PathFollower(const Route& route, double cruise_mps, const VehicleGeometry& geometry,
                           const PathFollowerConfig& config)
    : config_(config), geometry_(geometry), path_(route, cruise_mps, config) {}

DriveCommand PathFollower::Update(double t, const Eigen::Isometry3d& T_world_body_true,
                                  double speed_mps, bool hold) {
  if (t < next_update_t_) return command_;
  const double dt = std::clamp(t - last_t_, 0.0, 0.1);
  last_t_ = t;
  next_update_t_ = t + config_.control_period_s - 1e-9;

  // A parked or arriving car: brakes only, so the pose source is not asked (an estimator may
  // still be initialising during the static start). Per wheel: a quarter of the force for a
  // comfortable 2 m/s^2 while still rolling, m g r once at rest (a holding capacity of 4 g,
  // far above what any slope in a scene needs).
  auto brake = [&] {
    integral_ = 0;
    v_ref_ = 0;
    command_.drive_torque_nm = 0;
    const double m = geometry_.mass_kg, r = geometry_.wheel_radius_m;
    command_.brake_torque_nm =
        std::abs(speed_mps) > 0.05 ? 0.25 * m * 2.0 * r : m * kWorldGravity * r;
    return command_;
  };
  if (hold || reached_end_) return brake();

  const std::optional<Eigen::Isometry3d> source =
      pose_source_ ? pose_source_(t) : std::optional<Eigen::Isometry3d>(T_world_body_true);
  if (!source) return brake();
  const Eigen::Isometry3d& T = *source;
  s_ = path_.Project(T.translation().head<2>(), s_ - 2.0, s_ + 5.0);
  if (s_ >= path_.length() - 0.05) {
    reached_end_ = true;
    return brake();
  }

  const double v_plan = std::max(path_.Speed(s_), config_.end_speed_mps);
  const double v_prev = v_ref_;
  v_ref_ = std::min(v_plan, v_ref_ + config_.accel_max_mps2 * dt);
  const double a_ff = dt > 0 ? (v_ref_ - v_prev) / dt : 0.0;
  const double climb_sin = T.linear()(2, 0);  // z component of the body's forward axis

  // Longitudinal: feed-forward of the reference's acceleration and of the grade, PI on speed.
  const double error = v_ref_ - speed_mps;
  const double integral_cap = 1.0 / std::max(config_.speed_ki, 1e-6);  // 1 m/s^2 of authority
  integral_ = std::clamp(integral_ + error * dt, -integral_cap, integral_cap);
  const double a_cmd = std::clamp(a_ff + config_.speed_kp * error + config_.speed_ki * integral_,
                                  -config_.decel_max_mps2, config_.accel_max_mps2);
  const double force = geometry_.mass_kg * (a_cmd + kWorldGravity * climb_sin);
  command_.drive_torque_nm = force > 0 ? 0.5 * force * geometry_.wheel_radius_m : 0.0;
  command_.brake_torque_nm = force < 0 ? -0.25 * force * geometry_.wheel_radius_m : 0.0;

  // Lateral: pure pursuit, rate-limited, then split into Ackermann angles.
  const double max_step = DegToRad(config_.steer_rate_dps) * dt;
  steer_ += std::clamp(Steer(T, speed_mps) - steer_, -max_step, max_step);
  const double k = std::tan(steer_) / geometry_.wheelbase_m;
  const double half_track = 0.5 * geometry_.track_m;
  command_.steer_left_rad = std::atan(geometry_.wheelbase_m * k / (1.0 - k * half_track));
  command_.steer_right_rad = std::atan(geometry_.wheelbase_m * k / (1.0 + k * half_track));
  return command_;
}

double PathFollower::Steer(const Eigen::Isometry3d& T, double speed_mps) const {
  // Target on the path a lookahead ahead of the body; the pursuit arc starts at the rear axle.
  const double lookahead = config_.lookahead_min_m + config_.lookahead_time_s * speed_mps;
  const Eigen::Vector2d target = path_.At(s_ + lookahead).p;
  const Eigen::Vector2d rear = (T * geometry_.rear_axle_body).head<2>();
  const double heading = std::atan2(T.linear()(1, 0), T.linear()(0, 0));
  const double s_rear = path_.Project(rear, s_ - 5.0, s_);
  // Pure pursuit alone cuts into curves (its chord turns the car early and too little); the
  // path's curvature plus the difference between the pursuit curvature of the actual pose and
  // that of the ideal pose on the path tracks arcs exactly and keeps pursuit's error dynamics.
  const ReferencePath::Sample ideal = path_.At(s_rear);
  const double feedback =
      PursuitCurvature(rear, heading, target) - PursuitCurvature(ideal.p, ideal.heading, target);
  double k = path_.At(s_rear + config_.curvature_preview_s * speed_mps).curvature + feedback;
  // Limit the curvature so that the inner wheel stays within max_steer.
  const double max_inner = std::tan(DegToRad(config_.max_steer_deg));
  const double k_max = 1.0 / (geometry_.wheelbase_m / max_inner + 0.5 * geometry_.track_m);
  k = std::clamp(k, -k_max, k_max);
  return std::atan(geometry_.wheelbase_m * k);
}

}  // namespace galio
