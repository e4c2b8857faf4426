// RouteProximity: the windowed route check answers exactly as DistanceToRoute would, for a car
// following the route (which revisits streets), for one that drifts off it, and after jumps.
#include <gtest/gtest.h>

#include <random>

#include "sim/path_follower.h"
#include "sim/scene.h"

namespace galio {
namespace {

// Points every 3 cm along the route (a car at 15 m/s sampled every 2 ms), offset sideways by a
// slow wobble that now and then takes it several metres off.
std::vector<Eigen::Vector2d> Walk(const Route& route, double amplitude_m) {
  std::vector<Eigen::Vector2d> out;
  const auto& w = route.waypoints;
  const size_t segments = route.closed ? w.size() : w.size() - 1;
  double s = 0;
  for (size_t i = 0; i < segments; ++i) {
    const Eigen::Vector2d a = w[i], b = w[(i + 1) % w.size()];
    const double len = (b - a).norm();
    const Eigen::Vector2d side =
        len > 0 ? Eigen::Vector2d(-(b - a).y() / len, (b - a).x() / len) : Eigen::Vector2d(0, 0);
    for (double f = 0; f < len; f += 0.03, s += 0.03) {
      out.push_back(a + (f / len) * (b - a) + amplitude_m * std::sin(s / 40.0) * side);
    }
  }
  return out;
}

TEST(RouteProximity, AgreesWithDistanceToRoute) {
  const Scene scene = LoadScene("industrial", 1);
  for (double amplitude : {0.5, 7.0}) {
    RouteProximity near(scene.route);
    int outside = 0;
    for (const Eigen::Vector2d& p : Walk(scene.route, amplitude)) {
      const bool exact = DistanceToRoute(scene.route, p) <= 5.0;
      ASSERT_EQ(near.Within(p, 5.0), exact) << p.transpose();
      outside += !exact;
    }
    if (amplitude > 5) {
      EXPECT_GT(outside, 1000);
    }
  }
  // Jumps anywhere in the scene, and thresholds that are often crossed.
  RouteProximity near(scene.route);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> x(scene.min_xy.x(), scene.max_xy.x());
  std::uniform_real_distribution<double> y(scene.min_xy.y(), scene.max_xy.y());
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d p(x(rng), y(rng));
    for (double d : {1.0, 5.0, 30.0}) {
      ASSERT_EQ(near.Within(p, d), DistanceToRoute(scene.route, p) <= d) << p.transpose();
    }
  }
}

TEST(RouteProximity, OpenRouteAndSinglePoint) {
  Route open;
  open.closed = false;
  open.waypoints = {{0, 0}, {10, 0}, {10, 10}};
  RouteProximity near(open);
  EXPECT_TRUE(near.Within({5, 0.5}, 1.0));
  EXPECT_FALSE(near.Within({0, 10}, 8.0));  // 10 m from both legs, 7.1 from a closing one
  EXPECT_TRUE(near.Within({11, 9}, 1.5));
  Route dot;
  dot.waypoints = {{2, 2}};
  RouteProximity near_dot(dot);
  EXPECT_TRUE(near_dot.Within({2, 3}, 1.5));
  EXPECT_FALSE(near_dot.Within({2, 5}, 1.5));
}

}  // namespace
}  // namespace galio
