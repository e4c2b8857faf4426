#include "closed_loop/taught_route.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "closed_loop/localization_output.h"
#include "estimator/gnss/yaw_alignment.h"

namespace galio {
namespace {

Eigen::Matrix2d Rot2(double yaw) { return Eigen::Rotation2Dd(yaw).toRotationMatrix(); }

}  // namespace

TaughtRoute::TaughtRoute(std::vector<Eigen::Vector2d> route_xy,
                         std::vector<Eigen::Vector2d> taught_xy, std::vector<bool> fixed,
                         const TaughtRouteConfig& config)
    : config_(config),
      route_(std::move(route_xy)),
      taught_map_(std::move(taught_xy)),
      fixed_(std::move(fixed)) {
  if (fixed_.empty()) fixed_.assign(taught_map_.size(), true);
  if (fixed_.size() != taught_map_.size()) {
    throw std::invalid_argument("TaughtRoute: one fixed flag per taught point");
  }
}

std::pair<Eigen::Vector2d, double> TaughtRoute::NearestOnRoute(const Eigen::Vector2d& p) const {
  Eigen::Vector2d best = route_.empty() ? p : route_.front();
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < route_.size(); ++i) {
    const Eigen::Vector2d a = route_[i], ab = route_[i + 1] - route_[i];
    const double len2 = ab.squaredNorm();
    // Beyond its ends the route goes on straight, as the path follower takes it (a car
    // standing at the start has its rear axle behind the route's first point).
    const double lo = i == 0 ? -std::numeric_limits<double>::infinity() : 0.0;
    const double hi = i + 2 == route_.size() ? std::numeric_limits<double>::infinity() : 1.0;
    const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, lo, hi) : 0.0;
    const Eigen::Vector2d q = a + s * ab;
    const double d = (p - q).norm();
    if (d < best_d) {
      best_d = d;
      best = q;
    }
  }
  return {best, best_d};
}

std::optional<Eigen::Isometry3d> TaughtRoute::Fit(const Eigen::Isometry3d& T_map_route) {
  offsets_.clear();
  taught_route_.clear();
  if (route_.size() < 2 || taught_map_.empty()) return std::nullopt;
  // p_route = R p_map + t, starting from the start found in the map.
  const double yaw0 = YawOf(T_map_route);
  Eigen::Matrix2d R = Rot2(-yaw0);
  Eigen::Vector2d t = -R * T_map_route.translation().head<2>();
  std::vector<Eigen::Vector2d> nearest(taught_map_.size());
  std::vector<bool> matched(taught_map_.size());
  int n_matched = 0;
  double sum2 = 0;
  for (int it = 0; it <= config_.iterations; ++it) {
    n_matched = 0;
    sum2 = 0;
    // Each matched taught point and its route point: the 2D rigid motion that best turns the
    // one set onto the other is the GNSS yaw alignment's (Kabsch on the horizontal).
    std::vector<AlignmentPair> pairs;
    for (size_t i = 0; i < taught_map_.size(); ++i) {
      if (!fixed_[i]) continue;
      const auto [q, d] = NearestOnRoute(R * taught_map_[i] + t);
      nearest[i] = q;
      matched[i] = d <= config_.gate_m;
      if (!matched[i]) continue;
      ++n_matched;
      sum2 += d * d;
      pairs.push_back({{taught_map_[i].x(), taught_map_[i].y(), 0}, {q.x(), q.y(), 0}, 1.0});
    }
    if (it == 0) rms_found_m_ = n_matched > 0 ? std::sqrt(sum2 / n_matched) : 0;
    if (n_matched < 3 || it == config_.iterations) break;
    const std::optional<YawAlignment> a = AlignYawAndOffset(pairs);
    if (!a) break;
    R = Rot2(a->yaw_rad);
    t = a->T_enu_odom.translation().head<2>();
  }
  rms_m_ = n_matched > 0 ? std::sqrt(sum2 / n_matched) : 0;
  const double n_fixed = static_cast<double>(std::count(fixed_.begin(), fixed_.end(), true));
  if (n_matched < config_.min_share * n_fixed || rms_m_ > config_.max_rms_m ||
      rms_found_m_ - rms_m_ < config_.min_gain_m) {
    return std::nullopt;
  }
  for (size_t i = 0; i < taught_map_.size(); ++i) {
    taught_route_.push_back(R * taught_map_[i] + t);
    offsets_.push_back(matched[i] ? Eigen::Vector2d(nearest[i] - taught_route_.back())
                                  : Eigen::Vector2d::Zero());
  }
  SmoothOffsets(matched);
  // Back to the map: the fitted yaw and position, the start's own tilt and height kept.
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  Eigen::Isometry3d T = T_map_route;
  T.linear() = Eigen::AngleAxisd(-yaw - yaw0, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               T_map_route.rotation();
  T.translation().head<2>() = -Rot2(-yaw) * t;
  return T;
}

void TaughtRoute::SmoothOffsets(const std::vector<bool>& matched) {
  const double r2 = config_.smooth_radius_m * config_.smooth_radius_m;
  std::vector<Eigen::Vector2d> smoothed(offsets_.size(), Eigen::Vector2d::Zero());
  for (size_t i = 0; i < offsets_.size(); ++i) {
    if (!matched[i]) continue;
    int n = 0;
    for (size_t j = 0; j < offsets_.size(); ++j) {
      if (!matched[j] || (taught_route_[j] - taught_route_[i]).squaredNorm() > r2) continue;
      smoothed[i] += offsets_[j];
      ++n;
    }
    smoothed[i] /= n;  // n >= 1: i itself
  }
  // A point the fit did not use takes the offset of the last one it did before it (the first
  // after it at the path's start): across a stretch where the LiDAR saw only the ground, the
  // car's pose in the map is its odometry from where the map last held it, so the offset
  // there is the one it left with; the keyframes' own there are the mapping car's odometry.
  const size_t first = std::find(matched.begin(), matched.end(), true) - matched.begin();
  size_t last = first;
  for (size_t i = 0; i < offsets_.size(); ++i) {
    if (matched[i]) last = i;
    if (!matched[i] && last < offsets_.size()) smoothed[i] = smoothed[last];
  }
  offsets_ = std::move(smoothed);
}

Eigen::Isometry3d TaughtRoute::Repeat(const Eigen::Isometry3d& T_route_imu) const {
  if (offsets_.empty()) return T_route_imu;
  const Eigen::Vector2d p = T_route_imu.translation().head<2>();
  size_t k = 0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < taught_route_.size(); ++i) {
    const double d = (taught_route_[i] - p).squaredNorm();
    if (d < best) {
      best = d;
      k = i;
    }
  }
  if (best > config_.reach_m * config_.reach_m) return T_route_imu;
  Eigen::Isometry3d out = T_route_imu;
  out.translation().head<2>() += offsets_[k];
  return out;
}

}  // namespace galio
