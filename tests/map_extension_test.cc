// Adding to a saved map (map_extension.h) and the georeference from many sessions
// (georeference.h), on synthetic maps: a straight road with a keyframe every 2 m.
#include "estimator/mapping/map_extension.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace galio {
namespace {

Eigen::Isometry3d At(double x, double y) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << x, y, 0;
  return T;
}

// One session driving x from x0 to x1 along y, keyframes every 2 m with odometry edges, a fix
// every 2 m whose receiver is off by `offset` (plus 0.5 m of white noise).
SessionMap Session(double x0, double x1, double y, const Eigen::Vector3d& offset,
                   std::mt19937_64* rng) {
  SessionMap m;
  m.georeference.georeferenced = true;
  MapSession s;
  s.id = 1;
  m.sessions.push_back(s);
  std::normal_distribution<double> noise(0, 0.5);
  int id = 0;
  for (double x = x0; x <= x1 + 1e-9; x += 2, ++id) {
    MapKeyframe k;
    k.id = id;
    k.session = 1;
    k.t = id * 0.3;
    k.T_map_imu = At(x, y);
    k.features_imu.surfaces.emplace_back(1, 2, 3);
    m.keyframes.push_back(k);
    if (id > 0) {
      MapEdge e;
      e.a = id - 1;
      e.b = id;
      e.T_a_b = At(2, 0);
      e.sigma.setConstant(0.01);
      m.edges.push_back(e);
    }
    MapFix f;
    f.session = 1;
    f.t = k.t;
    f.antenna_map = k.T_map_imu.translation();
    f.antenna_enu = f.antenna_map + offset + Eigen::Vector3d(noise(*rng), noise(*rng), noise(*rng));
    f.used = true;
    m.fixes.push_back(f);
    m.dense.points.push_back({static_cast<float>(x), 5.0f, 1.0f, 10.0f});  // a wall beside it
  }
  return m;
}

TEST(MapExtension, ASecondSessionAddsOnlyItsNewPlacesAndTiesThemToTheMap) {
  std::mt19937_64 rng(3);
  SessionMap map = Session(0, 100, 0, Eigen::Vector3d::Zero(), &rng);
  // The second session drives the same road 0.3 m aside, then 50 m of road the map lacks.
  const SessionMap second = Session(0, 150, 0.3, Eigen::Vector3d(1, -1, 0), &rng);
  const MapExtensionReport r = ExtendMap(second, {}, MapExtensionConfig(), &map);
  ASSERT_EQ(r.sessions.size(), 1u);
  EXPECT_EQ(r.sessions[0], 2);
  EXPECT_EQ(map.sessions.size(), 2u);
  EXPECT_EQ(r.duplicates, 51);       // x = 0 .. 100: the places the map has
  EXPECT_EQ(r.keyframes_added, 25);  // x = 102 .. 150
  EXPECT_EQ(map.keyframes.size(), 51u + 25u);
  // Keyframe ids stay unique; the new ones belong to the new session.
  for (size_t i = 51; i < map.keyframes.size(); ++i) {
    EXPECT_EQ(map.keyframes[i].session, 2);
    EXPECT_EQ(map.keyframes[i].id, static_cast<int>(i));
  }
  // Inter-session edges from the new keyframes within 10 m of the map's (x = 102 .. 108).
  EXPECT_EQ(r.inter_session_edges, 4);
  int inter = 0, odometry_new = 0;
  for (const MapEdge& e : map.edges) {
    if (e.kind == MapEdge::Kind::kInterSession) {
      ++inter;
      EXPECT_EQ(e.a, 50);  // the map's last keyframe, at x = 100
      const Eigen::Vector3d expected =
          map.keyframes[e.b].T_map_imu.translation() - map.keyframes[e.a].T_map_imu.translation();
      EXPECT_LT((e.T_a_b.translation() - expected).norm(), 1e-9);
    } else if (e.kind == MapEdge::Kind::kOdometry && e.a >= 51) {
      ++odometry_new;
    }
  }
  EXPECT_EQ(inter, 4);
  EXPECT_EQ(odometry_new, 24);  // the kept ones chained in order
  // Fixes of both sessions; the dense map gained only the new stretch's points.
  EXPECT_EQ(map.fixes.size(), 51u + 76u);
  EXPECT_EQ(r.dense_added, 25u);
  // Extending again with the same drive adds no keyframe.
  const MapExtensionReport again = ExtendMap(second, {}, MapExtensionConfig(), &map);
  EXPECT_EQ(again.keyframes_added, 0);
  EXPECT_EQ(again.duplicates, 76);
  EXPECT_EQ(map.sessions.size(), 3u);
}

TEST(MapExtension, OdometryIsChainedThroughDroppedKeyframes) {
  std::mt19937_64 rng(4);
  SessionMap map = Session(20, 40, 0, Eigen::Vector3d::Zero(), &rng);
  // From x = 0 to 60: kept 0 .. 18, dropped 20 .. 40, kept 42 .. 60.
  const SessionMap second = Session(0, 60, 0, Eigen::Vector3d::Zero(), &rng);
  ExtendMap(second, {}, MapExtensionConfig(), &map);
  const MapKeyframe* k18 = nullptr;
  const MapKeyframe* k42 = nullptr;
  for (const MapKeyframe& k : map.keyframes) {
    if (k.session != 2) continue;
    if (std::abs(k.T_map_imu.translation().x() - 18) < 1e-9) k18 = &k;
    if (std::abs(k.T_map_imu.translation().x() - 42) < 1e-9) k42 = &k;
  }
  ASSERT_TRUE(k18 && k42);
  bool found = false;
  for (const MapEdge& e : map.edges) {
    if (e.kind != MapEdge::Kind::kOdometry || e.a != k18->id || e.b != k42->id) continue;
    found = true;
    EXPECT_NEAR(e.T_a_b.translation().x(), 24, 1e-9);
    EXPECT_NEAR(e.sigma[0], 0.01 * std::sqrt(12.0), 1e-9);  // 12 steps of 0.01 m
  }
  EXPECT_TRUE(found);
}

TEST(Georeference, IndependentSessionsAverageTheirReceiversOffsetsDown) {
  // The map frame is the first session's, which its own fixes pulled 3 m east and 2 m north
  // of the truth; every later session's receiver has an offset of its own.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> offset(0, 2.5);
  const Eigen::Vector3d b1(3, 2, 0);
  SessionMap map = Session(0, 200, 0, Eigen::Vector3d::Zero(), &rng);  // residual 0: b1 absorbed
  GeoreferenceConfig config;
  const GeoreferenceReport one = EstimateGeoreference(config, &map);
  EXPECT_EQ(one.sessions, 1);
  EXPECT_NEAR(one.sigma_m.x(), 2.5, 0.1);  // one session: its receiver's offset
  Eigen::Vector3d sum_b = b1;
  const int sessions = 40;
  for (int s = 2; s <= sessions; ++s) {
    const Eigen::Vector3d b(offset(rng), offset(rng), 0);
    sum_b += b;
    // Session s's fixes against the map: where the map puts the antenna is the truth plus b1.
    ExtendMap(Session(0, 200, 0, b - b1, &rng), {}, MapExtensionConfig(), &map);
  }
  const GeoreferenceReport r = EstimateGeoreference(config, &map);
  EXPECT_EQ(r.sessions, sessions);
  // The map's ENU position error after the correction: the mean of the offsets, a 1/sqrt(N)
  // of one session's.
  const Eigen::Vector3d error = map.georeference.T_enu_map.translation() + b1 - sum_b / sessions;
  EXPECT_LT(error.head<2>().norm(), 0.05);               // only the fixes' white noise is left
  const Eigen::Vector3d truth_error = sum_b / sessions;  // the true ENU error that remains
  EXPECT_LT(truth_error.head<2>().norm(), 3 * 2.5 / std::sqrt(sessions) * std::sqrt(2.0));
  EXPECT_NEAR(r.sigma_m.x(), 2.5 / std::sqrt(sessions), 0.05);
  EXPECT_GT(r.spread_m.x(), 1.5);  // the receivers disagree by about 2.5 m
  EXPECT_LT(r.spread_m.x(), 3.5);
  // Each session's offset estimate is its offset relative to the sessions' mean.
  EXPECT_GT(map.sessions[1].gps_offset_sigma_m.x(), 0);
}

TEST(Georeference, AMapWithoutGeoreferenceIsLeftAlone) {
  std::mt19937_64 rng(1);
  SessionMap map = Session(0, 50, 0, Eigen::Vector3d(5, 5, 0), &rng);
  map.georeference.georeferenced = false;
  EXPECT_EQ(EstimateGeoreference(GeoreferenceConfig(), &map).sessions, 0);
  EXPECT_EQ(map.georeference.T_enu_map.translation(), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace galio
