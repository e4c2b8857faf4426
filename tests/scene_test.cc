// The three shipped scenes meet what the simulations need (route lengths, loop closures, a GPS
// canyon, an open harbour beside water, clearance, movers that pass the ego vehicle), and
// loading is deterministic per seed. Loader errors and geometry: scene_file_test.cc.
#include "sim/scene.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <vector>

namespace galio {
namespace {

constexpr double kClearance = 3.0;      // route centre line to any object [m]
constexpr double kCanopyFreeZ = 4.5;    // canopy above this may overhang the route [m]
constexpr double kEgoSpeed = 20 / 3.6;  // [m/s]

double BoxHeightAboveGround(const Scene& s, const Box& b) {
  return b.center.z() + 0.5 * b.size.z() - s.terrain.Height(b.center.x(), b.center.y());
}

// Distance from p to an oriented rectangle's footprint (0 inside).
double PointToBox(const Eigen::Vector2d& p, const Box& b) {
  const Eigen::Vector2d d = p - b.center.head<2>();
  const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  return (local.cwiseAbs() - 0.5 * b.size.head<2>()).cwiseMax(0.0).norm();
}

// Range along a horizontal ray to a box footprint, or infinity.
double RayToBox(const Eigen::Vector2d& p, const Eigen::Vector2d& dir, const Box& b) {
  const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  const Eigen::Vector2d d = p - b.center.head<2>();
  const Eigen::Vector2d o(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  const Eigen::Vector2d v(c * dir.x() + s * dir.y(), -s * dir.x() + c * dir.y());
  double t0 = 0, t1 = 1e9;
  for (int k = 0; k < 2; ++k) {
    const double h = 0.5 * b.size[k];
    if (std::abs(v[k]) < 1e-12) {
      if (std::abs(o[k]) > h) return INFINITY;
      continue;
    }
    double ta = (-h - o[k]) / v[k], tb = (h - o[k]) / v[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 ? t0 : INFINITY;
}

Eigen::Vector2d Heading(const Route& r, size_t i) {
  const size_t n = r.waypoints.size();
  return (r.waypoints[(i + 1) % n] - r.waypoints[(i + n - 1) % n]).normalized();
}

struct SceneCase {
  std::string name;
  double min_length_m;
  double max_length_m;
};

class ShippedScene : public ::testing::TestWithParam<SceneCase> {};

TEST_P(ShippedScene, LoadsWithADrivableClosedRoute) {
  const SceneCase& c = GetParam();
  const Scene scene = LoadScene(c.name, 1);
  const Route& r = scene.route;
  EXPECT_EQ(scene.name, c.name);
  ASSERT_TRUE(r.closed);
  ASSERT_GT(r.waypoints.size(), 100u);
  EXPECT_LT(r.waypoints.front().norm(), 1e-9);
  EXPECT_DOUBLE_EQ(r.speed_kmh, 20);
  EXPECT_GE(r.Length(), c.min_length_m);
  EXPECT_LE(r.Length(), c.max_length_m);
  // Even 1 m steps, including the closing step back to the start, and no corner sharper than
  // the 4 m minimum radius (heading change per step <= step / radius).
  const size_t n = r.waypoints.size();
  double max_turn = 0;
  for (size_t i = 0; i < n; ++i) {
    const double step = (r.waypoints[(i + 1) % n] - r.waypoints[i]).norm();
    ASSERT_NEAR(step, 1.0, 0.05) << "step " << i;
    const Eigen::Vector2d a = Heading(r, i), b = Heading(r, (i + 1) % n);
    max_turn = std::max(max_turn, std::acos(std::min(1.0, a.dot(b))));
  }
  EXPECT_LE(max_turn, 1.0 / 4.0 + 0.01);
  EXPECT_GT(max_turn, 0.05);  // the corners are arcs, not straight-through
  const size_t objects = scene.boxes.size() + scene.cylinders.size() + scene.trees.size();
  EXPECT_GE(objects, 20u);
  EXPECT_LE(objects, 600u);
  EXPECT_FALSE(scene.movers.empty());
  EXPECT_NE(scene.origin.latitude, 0.0);
  std::cout << c.name << ": route " << r.Length() << " m, " << scene.boxes.size() << " boxes, "
            << scene.cylinders.size() << " cylinders, " << scene.trees.size() << " trees, "
            << scene.movers.size() << " movers, " << scene.water.size() << " water regions\n";
}

// An independent, point-sampled check of the loader's clearance rule.
TEST_P(ShippedScene, NothingStandsWithinThreeMetresOfTheRoute) {
  const Scene scene = LoadScene(GetParam().name, 3);
  const double tol = 0.05;  // 1 m sampling can only overestimate the distance by less
  for (const Eigen::Vector2d& p : scene.route.waypoints) {
    for (const Box& b : scene.boxes) ASSERT_GE(PointToBox(p, b), kClearance - tol) << b.kind;
    for (const Cylinder& c : scene.cylinders) {
      ASSERT_GE((p - c.base.head<2>()).norm() - c.radius_m, kClearance - tol) << c.kind;
    }
    for (const Tree& t : scene.trees) {
      const bool low_canopy = t.canopy_center_z_m - t.canopy_radii.z() < kCanopyFreeZ;
      const double r = low_canopy ? t.canopy_radii.head<2>().maxCoeff() : t.trunk_radius_m;
      ASSERT_GE((p - t.base.head<2>()).norm() - r, kClearance - tol);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedScene,
                         ::testing::Values(SceneCase{"block", 300, 400},
                                           SceneCase{"industrial", 1100, 1450},
                                           SceneCase{"harbor", 1500, 1900}),
                         [](const auto& info) { return info.param.name; });

bool SameBox(const Box& a, const Box& b) {
  return a.kind == b.kind && a.center == b.center && a.size == b.size && a.yaw_rad == b.yaw_rad &&
         a.material == b.material;
}
bool SameTree(const Tree& a, const Tree& b) {
  return a.base == b.base && a.trunk_radius_m == b.trunk_radius_m &&
         a.canopy_radii == b.canopy_radii && a.canopy_center_z_m == b.canopy_center_z_m &&
         a.mean_free_path_m == b.mean_free_path_m;
}
bool SameCylinder(const Cylinder& a, const Cylinder& b) {
  return a.kind == b.kind && a.base == b.base && a.radius_m == b.radius_m &&
         a.height_m == b.height_m;
}

TEST(SceneLoad, SeedDecidesScatterButNotExplicitObjects) {
  const Scene a = LoadScene("industrial", 7);
  const Scene b = LoadScene("industrial", 7);
  const Scene c = LoadScene("industrial", 8);
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  ASSERT_EQ(a.trees.size(), b.trees.size());
  ASSERT_EQ(a.cylinders.size(), b.cylinders.size());
  for (size_t i = 0; i < a.boxes.size(); ++i) EXPECT_TRUE(SameBox(a.boxes[i], b.boxes[i])) << i;
  for (size_t i = 0; i < a.trees.size(); ++i) EXPECT_TRUE(SameTree(a.trees[i], b.trees[i])) << i;
  for (size_t i = 0; i < a.cylinders.size(); ++i) {
    EXPECT_TRUE(SameCylinder(a.cylinders[i], b.cylinders[i])) << i;
  }
  EXPECT_EQ(a.route.waypoints, b.route.waypoints);

  // Explicit objects (listed first, as many as the file lists) do not depend on the seed.
  const YAML::Node file = YAML::LoadFile(ScenesDirectory() + "/industrial.yaml");
  const size_t explicit_boxes = file["boxes"].size(), explicit_trees = file["trees"].size();
  ASSERT_GT(explicit_boxes, 10u);
  ASSERT_GT(a.boxes.size(), explicit_boxes);
  for (size_t i = 0; i < explicit_boxes; ++i) EXPECT_TRUE(SameBox(a.boxes[i], c.boxes[i])) << i;
  for (size_t i = 0; i < explicit_trees; ++i) EXPECT_TRUE(SameTree(a.trees[i], c.trees[i])) << i;
  EXPECT_EQ(a.route.waypoints, c.route.waypoints);
  ASSERT_EQ(a.movers.size(), c.movers.size());
  EXPECT_EQ(a.movers[0].path, c.movers[0].path);
  // Scattered trees differ in place and shape.
  size_t differing = 0;
  const size_t common = std::min(a.trees.size(), c.trees.size());
  for (size_t i = explicit_trees; i < common; ++i) differing += !SameTree(a.trees[i], c.trees[i]);
  EXPECT_GT(differing, (common - explicit_trees) / 2);
}

TEST(SceneLoad, IndustrialHasANarrowStreetBetweenTallBuildingsOnTheRoute) {
  const Scene s = LoadScene("industrial", 1);
  int canyon_points = 0;
  for (size_t i = 0; i < s.route.waypoints.size(); ++i) {
    const Eigen::Vector2d p = s.route.waypoints[i];
    const Eigen::Vector2d h = Heading(s.route, i);
    const Eigen::Vector2d left(-h.y(), h.x());
    double dl = INFINITY, dr = INFINITY;
    for (const Box& b : s.boxes) {
      if (BoxHeightAboveGround(s, b) < 20.0) continue;
      dl = std::min(dl, RayToBox(p, left, b));
      dr = std::min(dr, RayToBox(p, -left, b));
    }
    if (dl + dr <= 12.0) ++canyon_points;  // both walls >= 20 m high, <= 12 m apart
  }
  EXPECT_GE(canyon_points, 60);  // metres of route in the canyon
}

TEST(SceneLoad, IndustrialRouteRevisitsStreetsOnRollingGroundWithBumps) {
  const Scene s = LoadScene("industrial", 1);
  const auto& w = s.route.waypoints;
  // Loop closures: route points driven again more than 100 m of route later.
  int revisited = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    for (size_t j = i + 100; j < w.size(); ++j) {
      if ((w[i] - w[j]).norm() < 1.0) {
        ++revisited;
        break;
      }
    }
  }
  EXPECT_GE(revisited, 250);
  // Ground relief along the route.
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& p : w) {
    lo = std::min(lo, s.terrain.Height(p.x(), p.y()));
    hi = std::max(hi, s.terrain.Height(p.x(), p.y()));
  }
  EXPECT_GE(hi - lo, 1.5);
  EXPECT_LE(hi - lo, 8.0);
  // Speed bumps the route drives over.
  int crossed = 0;
  for (const Terrain::SpeedBump& bump : s.terrain.bumps) {
    Terrain only;
    only.bumps = {bump};
    bool hit = false;
    for (const auto& p : w) hit = hit || only.Height(p.x(), p.y()) > 0.5 * bump.height_m;
    crossed += hit;
  }
  EXPECT_GE(crossed, 5);
}

// The ego vehicle driving at 20 km/h meets a mover driving the other way, never hitting it.
void ExpectHeadOnPass(const std::string& name) {
  const Scene s = LoadScene(name, 1);
  const auto& w = s.route.waypoints;
  int head_on = 0;
  double closest = INFINITY;
  for (const MovingVehicle& m : s.movers) {
    for (size_t i = 0; i < w.size(); ++i) {
      const MoverPose pose = MoverPoseAt(m, i * 1.0 / kEgoSpeed);
      const double d = (pose.xy - w[i]).norm();
      closest = std::min(closest, d);
      const Eigen::Vector2d mover_dir(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad));
      if (d < 15.0 && mover_dir.dot(Heading(s.route, i)) < -0.9) ++head_on;
    }
  }
  EXPECT_GE(head_on, 2) << name;
  EXPECT_GE(closest, 3.0) << name;
}

TEST(SceneLoad, MovingVehiclesPassTheEgoVehicleHeadOn) {
  ExpectHeadOnPass("industrial");
  ExpectHeadOnPass("harbor");
}

TEST(SceneLoad, HarborIsAWideOpenQuayBesideWater) {
  const Scene h = LoadScene("harbor", 1);
  EXPECT_GE(h.max_xy.x() - h.min_xy.x(), 600);
  EXPECT_GE(h.max_xy.y() - h.min_xy.y(), 300);
  ASSERT_FALSE(h.water.empty());
  const WaterRegion& water = h.water[0];
  EXPECT_NEAR(water.level_m, -2.0, 1.0);
  // The water lies beyond the ground's north edge (the quay edge), which a quay wall faces
  // from below the water level to above the quay.
  double water_lo = INFINITY, water_area2 = 0;
  for (size_t i = 0; i < water.polygon.size(); ++i) {
    const Eigen::Vector2d& a = water.polygon[i];
    const Eigen::Vector2d& b = water.polygon[(i + 1) % water.polygon.size()];
    water_lo = std::min(water_lo, a.y());
    water_area2 += a.x() * b.y() - b.x() * a.y();
  }
  EXPECT_NEAR(water_lo, h.max_xy.y(), 1e-9);
  EXPECT_GE(std::abs(water_area2) / 2, 600.0 * 30.0);
  bool quay_wall = false;
  for (const Box& b : h.boxes) {
    if (b.kind != "quay_wall") continue;
    quay_wall = b.center.y() + 0.5 * b.size.y() == h.max_xy.y() &&
                b.center.z() - 0.5 * b.size.z() < water.level_m &&
                BoxHeightAboveGround(h, b) > 0.0 && b.size.x() >= 600;
  }
  EXPECT_TRUE(quay_wall);
  // Few features near the route: objects within 30 m per route point, against the industrial
  // estate.
  auto features = [](const Scene& s) {
    double count = 0;
    for (const auto& p : s.route.waypoints) {
      for (const Box& b : s.boxes) count += PointToBox(p, b) < 30.0;
      for (const Cylinder& c : s.cylinders) count += (c.base.head<2>() - p).norm() < 30.0;
      for (const Tree& t : s.trees) count += (t.base.head<2>() - p).norm() < 30.0;
    }
    return count / s.route.waypoints.size();
  };
  const double harbor = features(h), industrial = features(LoadScene("industrial", 1));
  EXPECT_LT(harbor, 0.25 * industrial) << harbor << " vs " << industrial;
}

}  // namespace
}  // namespace galio
