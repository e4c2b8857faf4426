// Sessions of one world: the scene seed apart from the noise seed, the start anywhere on the
// route, the traffic shuffled; and the defaults leaving a drive as it was.
#include "sim/session.h"

#include <gtest/gtest.h>

#include "common/params.h"
#include "sim/dataset_meta.h"
#include "sim/path_follower.h"
#include "sim/simulation.h"

namespace galio {
namespace {

Route Square(bool closed) {
  Route r;
  r.waypoints = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  r.closed = closed;
  return r;
}

Scene WithRoute(const Route& route) {
  Scene s;
  s.name = "square";
  s.route = route;
  return s;
}

TEST(Session, DefaultsLeaveTheSceneAsItWas) {
  const Scene scene = LoadScene("block", 3);
  const Scene same = SessionScene(scene, SessionConfig(), 3);
  EXPECT_EQ(same.route.waypoints, scene.route.waypoints);
  ASSERT_EQ(same.movers.size(), scene.movers.size());
  for (size_t i = 0; i < scene.movers.size(); ++i) {
    EXPECT_EQ(same.movers[i].start_offset_m, scene.movers[i].start_offset_m);
    EXPECT_EQ(same.movers[i].speed_mps, scene.movers[i].speed_mps);
  }
  EXPECT_EQ(SceneSeed(SessionConfig(), 3), 3u);
  SessionConfig other;
  other.scene_seed = 11;
  EXPECT_EQ(SceneSeed(other, 3), 11u);
}

TEST(Session, AClosedRouteStartsThereAndComesBackRoundToIt) {
  const Route square = Square(true);
  SessionConfig c;
  c.route_start_m = 150;  // half-way along the second side
  const Route r = SessionScene(WithRoute(square), c, 1).route;
  EXPECT_TRUE(r.closed);
  EXPECT_NEAR(r.Length(), square.Length(), 1e-9);
  EXPECT_TRUE(r.waypoints.front().isApprox(Eigen::Vector2d(100, 50)));
  EXPECT_TRUE(r.waypoints[1].isApprox(Eigen::Vector2d(100, 100)));
  for (const Eigen::Vector2d& p : r.waypoints) EXPECT_LT(DistanceToRoute(square, p), 1e-9);
  // The old start is passed on the way round, 250 m in.
  EXPECT_LT((AlongRoute(r, 250).xy - Eigen::Vector2d(0, 0)).norm(), 1e-9);
}

TEST(Session, AnOpenRouteDrivesFromThereToItsEnd) {
  const Route open = Square(false);
  SessionConfig c;
  c.route_start_m = 50;
  const Route r = SessionScene(WithRoute(open), c, 1).route;
  EXPECT_FALSE(r.closed);
  EXPECT_NEAR(r.Length(), open.Length() - 50, 1e-9);
  EXPECT_TRUE(r.waypoints.front().isApprox(Eigen::Vector2d(50, 0)));
  EXPECT_TRUE(r.waypoints.back().isApprox(open.waypoints.back()));
}

TEST(Session, SpeedZonesMoveWithTheStartAndWrapRound) {
  Route square = Square(true);
  square.speed_zones = {{100, 180, 8}, {300, 390, 5}};
  SessionConfig c;
  c.route_start_m = 150;
  const std::vector<SpeedZone> z = SessionScene(WithRoute(square), c, 1).route.speed_zones;
  // [100, 180] becomes [350, 400] and [0, 30]; [300, 390] becomes [150, 240].
  ASSERT_EQ(z.size(), 3u);
  EXPECT_DOUBLE_EQ(z[0].from_m, 350);
  EXPECT_DOUBLE_EQ(z[0].to_m, 400);
  EXPECT_DOUBLE_EQ(z[1].from_m, 0);
  EXPECT_DOUBLE_EQ(z[1].to_m, 30);
  EXPECT_DOUBLE_EQ(z[2].from_m, 150);
  EXPECT_DOUBLE_EQ(z[2].to_m, 240);
}

TEST(Session, AStartBeyondTheRouteIsAnError) {
  SessionConfig c;
  c.route_start_m = 400;  // the closed square's length
  EXPECT_THROW(SessionScene(WithRoute(Square(true)), c, 1), ConfigError);
  c.route_start_m = 299.5;  // less than a metre left of the open one
  EXPECT_THROW(SessionScene(WithRoute(Square(false)), c, 1), ConfigError);
}

TEST(Session, ShuffledTrafficDependsOnTheSeedAndOnlyOnIt) {
  const Scene scene = LoadScene("industrial", 1);
  ASSERT_FALSE(scene.movers.empty());
  SessionConfig c;
  c.shuffle_traffic = true;
  const Scene a = SessionScene(scene, c, 5), again = SessionScene(scene, c, 5),
              b = SessionScene(scene, c, 6);
  int moved = 0;
  for (size_t i = 0; i < scene.movers.size(); ++i) {
    EXPECT_EQ(a.movers[i].start_offset_m, again.movers[i].start_offset_m);
    EXPECT_EQ(a.movers[i].speed_mps, again.movers[i].speed_mps);
    moved += a.movers[i].start_offset_m != b.movers[i].start_offset_m;
    EXPECT_GE(a.movers[i].speed_mps, 0.8 * scene.movers[i].speed_mps - 1e-9);
    EXPECT_LE(a.movers[i].speed_mps, 1.2 * scene.movers[i].speed_mps + 1e-9);
    EXPECT_EQ(a.movers[i].path, scene.movers[i].path);
  }
  EXPECT_EQ(moved, static_cast<int>(scene.movers.size()));
  EXPECT_EQ(a.route.waypoints, scene.route.waypoints);
}

TEST(Session, MetaDeclaresASessionAndTheRoadHeightAtItsStartOnlyWhenThereIsOne) {
  const Scene scene = LoadScene("industrial", 1);
  SimConfig config;
  const YAML::Node plain = DatasetMeta(
      {scene, config, 1, 0.1, Eigen::Isometry3d::Identity(), false, {}}, SimulationSummary());
  EXPECT_FALSE(plain["session"]);
  EXPECT_FALSE(plain["origin"]["start_road_height_m"]);
  config.session.route_start_m = 300;
  config.session.scene_seed = 9;
  const Scene session = SessionScene(scene, config.session, 1);
  const YAML::Node meta = DatasetMeta(
      {session, config, 1, 0.1, Eigen::Isometry3d::Identity(), false, {}}, SimulationSummary());
  EXPECT_EQ(meta["session"]["scene_seed"].as<int>(), 9);
  EXPECT_DOUBLE_EQ(meta["session"]["route_start_m"].as<double>(), 300);
  const Eigen::Vector2d start = session.route.waypoints.front();
  EXPECT_DOUBLE_EQ(meta["origin"]["start_road_height_m"].as<double>(),
                   scene.terrain.Height(start.x(), start.y()));
}

}  // namespace
}  // namespace galio
