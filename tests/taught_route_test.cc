#include "closed_loop/taught_route.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace galio {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A loop of 200 m by 80 m with rounded corners (10 m radius), sampled every 1 m, starting at
// the origin heading +x: the route as the car is given it.
std::vector<Eigen::Vector2d> Loop() {
  std::vector<Eigen::Vector2d> route;
  const double L = 180, W = 60, r = 10;
  const double arc = kPi / 2 * r, length = 2 * L + 2 * W + 4 * arc;
  for (double s = 0; s < length; s += 1.0) {
    double d = s;
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    const Eigen::Vector2d corner[4] = {{L, r}, {L, W + r}, {0, W + r}, {0, r}};
    const Eigen::Vector2d start[4] = {{0, 0}, {L + r, r}, {L, W + 2 * r}, {-r, W + r}};
    const Eigen::Vector2d dir[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    const double side[4] = {L, W, L, W};
    for (int k = 0; k < 4; ++k) {
      if (d < side[k]) {
        p = start[k] + d * dir[k];
        break;
      }
      d -= side[k];
      if (d < arc) {
        const double a = -kPi / 2 + k * kPi / 2 + d / r;
        p = corner[k] + r * Eigen::Vector2d(std::cos(a), std::sin(a));
        break;
      }
      d -= arc;
    }
    route.push_back(p);
  }
  return route;
}

Eigen::Isometry3d Pose2(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0);
  return T;
}

double Yaw(const Eigen::Isometry3d& T) { return std::atan2(T(1, 0), T(0, 0)); }

// Where the map puts a point of the route (its index i): T_map_route_true of it, bent by a map
// shape error (a heading error growing along the loop, up to bend_deg at its end).
Eigen::Vector2d InMap(const std::vector<Eigen::Vector2d>& route, double i,
                      const Eigen::Isometry3d& T_map_route_true, double bend_deg,
                      const Eigen::Vector2d& p) {
  const double bend = bend_deg * kPi / 180 * i / static_cast<double>(route.size());
  const Eigen::Vector2d bent = Eigen::Rotation2Dd(bend) * p;
  return (T_map_route_true * Eigen::Vector3d(bent.x(), bent.y(), 0)).head<2>();
}

// The mapping car's keyframes, every 2 m of the route, in the map: the route bent as InMap
// does, with the path follower's wander about the route (sigma 5 cm).
std::vector<Eigen::Vector2d> Taught(const std::vector<Eigen::Vector2d>& route,
                                    const Eigen::Isometry3d& T_map_route_true, double bend_deg) {
  std::mt19937 rng(7);
  std::normal_distribution<double> wander(0.0, 0.05);
  std::vector<Eigen::Vector2d> taught;
  for (size_t i = 0; i < route.size(); i += 2) {
    const Eigen::Vector2d p = route[i] + Eigen::Vector2d(wander(rng), wander(rng));
    taught.push_back(InMap(route, static_cast<double>(i), T_map_route_true, bend_deg, p));
  }
  return taught;
}

// The distance from q to the route.
double FromRoute(const std::vector<Eigen::Vector2d>& route, const Eigen::Vector2d& q) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < route.size(); ++i) {
    const Eigen::Vector2d a = route[i], ab = route[i + 1] - a;
    const double s = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    d = std::min(d, (q - a - s * ab).norm());
  }
  return d;
}

TEST(TaughtRoute, FitRecoversTheStartFromAPoorGuess) {
  const std::vector<Eigen::Vector2d> route = Loop();
  const Eigen::Isometry3d T_true = Pose2(500, -200, 1.1);
  TaughtRoute taught(route, Taught(route, T_true, 0.0));
  // The start found in the map: 1 deg and 1 m off.
  const Eigen::Isometry3d guess = T_true * Pose2(0.8, -0.6, 1.0 * kPi / 180);
  const std::optional<Eigen::Isometry3d> T = taught.Fit(guess);
  ASSERT_TRUE(T.has_value());
  EXPECT_TRUE(taught.fitted());
  // 5 cm of wander over about 250 keyframes: the start to a few centimetres, and the heading
  // to a few thousandths of a degree.
  EXPECT_LT((T->translation() - T_true.translation()).norm(), 0.03);
  EXPECT_LT(std::abs(Yaw(*T) - Yaw(T_true)) * 180 / kPi, 0.01);
  EXPECT_NEAR(taught.rms_m(), 0.05, 0.01);
}

TEST(TaughtRoute, RepeatPutsTheCarOnTheRouteWhereTheMappingCarWas) {
  const std::vector<Eigen::Vector2d> route = Loop();
  const Eigen::Isometry3d T_true = Pose2(-40, 30, -0.4);
  // The map bent by 0.6 deg over the loop: 1.9 m at the far end before the fit.
  const double bend_deg = 0.6;
  TaughtRoute taught(route, Taught(route, T_true, bend_deg));
  const std::optional<Eigen::Isometry3d> T = taught.Fit(T_true * Pose2(0.3, 0.2, 0.005));
  ASSERT_TRUE(T.has_value());
  // A car on the route (between the keyframes), localised in the bent map: the fitted start
  // alone leaves it a quarter of a metre off the route somewhere; repeated, it is on the route
  // to the wander averaged over the 15 m the offsets are smoothed over, and in the corners to
  // what the map's along-track error (up to 1.9 m) turns into across the 10 m radius. Away from
  // the loop's ends, where the synthetic bend jumps by its whole 0.6 deg.
  double worst_fit = 0, worst_repeat = 0, sum_repeat = 0;
  int n = 0;
  for (size_t i = 20; i + 21 < route.size(); ++i) {
    const Eigen::Vector2d q = 0.5 * (route[i] + route[i + 1]);
    const Eigen::Vector2d in_map = InMap(route, i + 0.5, T_true, bend_deg, q);
    const Eigen::Isometry3d T_route_imu = T->inverse() * Pose2(in_map.x(), in_map.y(), 0.3);
    const Eigen::Isometry3d repeated = taught.Repeat(T_route_imu);
    // Heading and height are not touched.
    EXPECT_TRUE(repeated.linear().isApprox(T_route_imu.linear()));
    EXPECT_DOUBLE_EQ(repeated.translation().z(), T_route_imu.translation().z());
    worst_fit = std::max(worst_fit, FromRoute(route, T_route_imu.translation().head<2>()));
    const double d = FromRoute(route, repeated.translation().head<2>());
    worst_repeat = std::max(worst_repeat, d);
    sum_repeat += d;
    ++n;
  }
  EXPECT_GT(worst_fit, 0.2);
  EXPECT_LT(worst_repeat, 0.1);
  EXPECT_LT(sum_repeat / n, 0.03);
  // Far from the taught path a pose is left as it is.
  const Eigen::Isometry3d far = Pose2(90, 40, 0);
  EXPECT_TRUE(taught.Repeat(far).isApprox(far));
}

TEST(TaughtRoute, TheMappingCarsWanderIsNotRepeated) {
  const std::vector<Eigen::Vector2d> route = Loop();
  const Eigen::Isometry3d T_true = Pose2(10, 20, 0.7);
  // A map without shape error: the keyframes are off the route by the wander alone (5 cm).
  const std::vector<Eigen::Vector2d> taught_xy = Taught(route, T_true, 0.0);
  TaughtRoute taught(route, taught_xy);
  // Found right, the start is left as it is: the fit would gain nothing over the wander.
  EXPECT_FALSE(taught.Fit(T_true).has_value());
  EXPECT_FALSE(taught.fitted());
  EXPECT_NEAR(taught.rms_found_m(), 0.07, 0.02);  // 5 cm in each of two axes
  // Found 0.5 m and 0.3 deg off, the fit puts it right, and the repeat leaves the wander.
  const std::optional<Eigen::Isometry3d> T = taught.Fit(T_true * Pose2(0.4, -0.3, 0.3 * kPi / 180));
  ASSERT_TRUE(T.has_value());
  EXPECT_LT((T->translation() - T_true.translation()).norm(), 0.03);
  double worst_wander = 0, worst_move = 0;
  for (const Eigen::Vector2d& p : taught_xy) {
    const Eigen::Isometry3d T_route_imu = T->inverse() * Pose2(p.x(), p.y(), 0.3);
    const Eigen::Vector2d q = T_route_imu.translation().head<2>();
    worst_wander = std::max(worst_wander, FromRoute(route, q));
    worst_move =
        std::max(worst_move, (taught.Repeat(T_route_imu).translation().head<2>() - q).norm());
  }
  // A pose where a keyframe was is moved by a centimetre or two, not onto the route.
  EXPECT_GT(worst_wander, 0.1);
  EXPECT_LT(worst_move, 0.04);
}

TEST(TaughtRoute, ABlindStretchCarriesTheOffsetTheCarEnteredWith) {
  const std::vector<Eigen::Vector2d> route = Loop();
  const Eigen::Isometry3d T_true = Pose2(5, 5, 0.2);
  std::vector<Eigen::Vector2d> taught_xy = Taught(route, T_true, 0.0);
  // The mapping car saw only the ground on the first long side's second half (keyframes 45
  // to 89): its keyframes there are its odometry, drifting 2 m to one side.
  std::vector<bool> fixed(taught_xy.size(), true);
  const Eigen::Vector2d side = T_true.linear().topLeftCorner<2, 2>() * Eigen::Vector2d(0, 1);
  for (size_t i = 45; i < 90; ++i) {
    fixed[i] = false;
    taught_xy[i] += 2.0 * (static_cast<double>(i) - 45) / 45 * side;
  }
  TaughtRoute taught(route, taught_xy, fixed);
  const std::optional<Eigen::Isometry3d> T = taught.Fit(T_true * Pose2(0.5, 0.5, 0.3 * kPi / 180));
  ASSERT_TRUE(T.has_value());
  // The drifted keyframes are not fitted to.
  EXPECT_LT((T->translation() - T_true.translation()).norm(), 0.03);
  // A car there on its own odometry, on the route, is moved by the offset it entered with
  // (centimetres), not by the drifted keyframes' (up to 2 m).
  for (double x = 100; x < 170; x += 5) {
    const Eigen::Isometry3d T_route_imu = Pose2(x, 0, 0);
    EXPECT_LT((taught.Repeat(T_route_imu).translation() - T_route_imu.translation()).norm(), 0.04)
        << x;
  }
  EXPECT_THROW(TaughtRoute(route, taught_xy, std::vector<bool>(3, true)), std::invalid_argument);
}

TEST(TaughtRoute, AMapOfAnotherRouteIsNotTaken) {
  const std::vector<Eigen::Vector2d> route = Loop();
  // The map's sessions drove a straight road, 600 m of it, through the start: at most the
  // loop's long side matches it.
  std::vector<Eigen::Vector2d> other;
  for (double s = -300; s < 300; s += 2) other.emplace_back(0.7071 * s, 0.7071 * s);
  TaughtRoute taught(route, other);
  EXPECT_FALSE(taught.Fit(Eigen::Isometry3d::Identity()).has_value());
  EXPECT_FALSE(taught.fitted());
  // Or the same loop, but mapped somewhere else: the start found in the map is not on it.
  TaughtRoute elsewhere(route, Taught(route, Pose2(400, 0, 0), 0.0));
  EXPECT_FALSE(elsewhere.Fit(Eigen::Isometry3d::Identity()).has_value());
  const Eigen::Isometry3d T = Pose2(3, 4, 0.2);
  EXPECT_TRUE(taught.Repeat(T).isApprox(T));
  // Nor an empty map.
  TaughtRoute empty(route, {});
  EXPECT_FALSE(empty.Fit(Eigen::Isometry3d::Identity()).has_value());
}

}  // namespace
}  // namespace galio
