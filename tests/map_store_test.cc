// The saved map: what is written is what is read; a write killed at any point leaves the
// previous map; a damaged or foreign map is a clear error and nothing is overwritten.
#include "maps/map_store.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "common/input_error.h"
#include "maps/keyframe_file.h"

namespace fs = std::filesystem;

namespace galio {
namespace {

class MapStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() /
            ("galio_map_store_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

Eigen::Isometry3d Pose(double x, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, 0.5 * x, 0.01 * x);
  return T;
}

SessionMap TwoSessions(int keyframes_per_session, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-40, 40);
  SessionMap map;
  map.georeference.georeferenced = true;
  map.georeference.latitude_deg = 51.3886;
  map.georeference.longitude_deg = 6.726;
  map.georeference.altitude_m = 77;
  map.georeference.T_enu_map = Pose(0.3, 0.001);
  map.georeference.sigma_enu_m = Eigen::Vector3d(0.8, 0.9, 1.5);
  int id = 0;
  for (int s = 1; s <= 2; ++s) {
    MapSession session;
    session.id = s;
    session.start_time_utc = s == 1 ? "2026-06-01T02:00:00Z" : "2026-06-03T15:30:00Z";
    session.dataset = "/data/session" + std::to_string(s);
    session.galio_version = "0.1 test";
    session.gps_offset_enu_m = Eigen::Vector3d(1.5 * s, -0.7, 0.2);
    session.gps_offset_sigma_m = Eigen::Vector3d(0.3, 0.3, 0.9);
    map.sessions.push_back(session);
    for (int k = 0; k < keyframes_per_session; ++k, ++id) {
      MapKeyframe f;
      f.id = id;
      f.session = s;
      f.t = 0.1 * k + 0.05;
      f.T_map_imu = Pose(2.0 * k, 0.01 * k);
      for (int i = 0; i < 30 + k; ++i) f.features_imu.surfaces.emplace_back(u(rng), u(rng), u(rng));
      for (int i = 0; i < 5; ++i) f.features_imu.edges.emplace_back(u(rng), u(rng), u(rng));
      for (int i = 0; i < 12; ++i) f.features_imu.ground.emplace_back(u(rng), u(rng), -1.4);
      map.keyframes.push_back(f);
      if (k > 0) {
        MapEdge e;
        e.a = id - 1;
        e.b = id;
        e.T_a_b = Pose(2.0, 0.01);
        map.edges.push_back(e);
      }
      MapFix fix;
      fix.session = s;
      fix.t = f.t;
      fix.antenna_enu = f.T_map_imu.translation() + Eigen::Vector3d(1, 2, 3);
      fix.antenna_map = f.T_map_imu.translation() + Eigen::Vector3d(0.1, -0.2, 0.7);
      fix.sigma_h_m = 2.5;
      fix.sigma_v_m = 5;
      fix.used = k % 3 != 0;
      map.fixes.push_back(fix);
    }
  }
  MapEdge inter;
  inter.kind = MapEdge::Kind::kInterSession;
  inter.a = 1;
  inter.b = keyframes_per_session + 1;
  inter.sigma << 0.05, 0.05, 0.05, 0.002, 0.002, 0.002;
  map.edges.push_back(inter);
  for (int i = 0; i < 500; ++i) {
    map.dense.points.push_back({static_cast<float>(u(rng)), static_cast<float>(u(rng)), 0.5f,
                                static_cast<float>(i % 256)});
  }
  return map;
}

void ExpectEqual(const SessionMap& a, const SessionMap& b) {
  EXPECT_EQ(a.georeference.georeferenced, b.georeference.georeferenced);
  EXPECT_DOUBLE_EQ(a.georeference.latitude_deg, b.georeference.latitude_deg);
  EXPECT_DOUBLE_EQ(a.georeference.longitude_deg, b.georeference.longitude_deg);
  EXPECT_DOUBLE_EQ(a.georeference.altitude_m, b.georeference.altitude_m);
  EXPECT_TRUE(a.georeference.T_enu_map.isApprox(b.georeference.T_enu_map, 1e-14));
  EXPECT_EQ(a.georeference.sigma_enu_m, b.georeference.sigma_enu_m);
  ASSERT_EQ(a.sessions.size(), b.sessions.size());
  for (size_t i = 0; i < a.sessions.size(); ++i) {
    EXPECT_EQ(a.sessions[i].id, b.sessions[i].id);
    EXPECT_EQ(a.sessions[i].start_time_utc, b.sessions[i].start_time_utc);
    EXPECT_EQ(a.sessions[i].dataset, b.sessions[i].dataset);
    EXPECT_EQ(a.sessions[i].galio_version, b.sessions[i].galio_version);
    EXPECT_EQ(a.sessions[i].gps_offset_enu_m, b.sessions[i].gps_offset_enu_m);
    EXPECT_EQ(a.sessions[i].gps_offset_sigma_m, b.sessions[i].gps_offset_sigma_m);
  }
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (size_t i = 0; i < a.keyframes.size(); ++i) {
    const MapKeyframe &x = a.keyframes[i], &y = b.keyframes[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.session, y.session);
    EXPECT_EQ(x.t, y.t);
    EXPECT_TRUE(x.T_map_imu.isApprox(y.T_map_imu, 1e-14));
    for (FeatureClass c : kAllFeatureClasses) {
      ASSERT_EQ(x.features_imu.Of(c).size(), y.features_imu.Of(c).size());
      for (size_t k = 0; k < x.features_imu.Of(c).size(); ++k) {
        // Stored as float32: within its rounding at tens of metres.
        EXPECT_LT((x.features_imu.Of(c)[k] - y.features_imu.Of(c)[k]).norm(), 1e-5);
      }
    }
  }
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (size_t i = 0; i < a.edges.size(); ++i) {
    EXPECT_EQ(a.edges[i].kind, b.edges[i].kind);
    EXPECT_EQ(a.edges[i].a, b.edges[i].a);
    EXPECT_EQ(a.edges[i].b, b.edges[i].b);
    EXPECT_TRUE(a.edges[i].T_a_b.isApprox(b.edges[i].T_a_b, 1e-14));
    EXPECT_EQ(a.edges[i].sigma, b.edges[i].sigma);
  }
  ASSERT_EQ(a.fixes.size(), b.fixes.size());
  for (size_t i = 0; i < a.fixes.size(); ++i) {
    EXPECT_EQ(a.fixes[i].session, b.fixes[i].session);
    EXPECT_NEAR(a.fixes[i].t, b.fixes[i].t, 1e-9);
    EXPECT_LT((a.fixes[i].antenna_enu - b.fixes[i].antenna_enu).norm(), 1e-6);
    EXPECT_LT((a.fixes[i].antenna_map - b.fixes[i].antenna_map).norm(), 1e-6);
    EXPECT_EQ(a.fixes[i].used, b.fixes[i].used);
  }
  ASSERT_EQ(a.dense.points.size(), b.dense.points.size());
  for (size_t i = 0; i < a.dense.points.size(); ++i) {
    EXPECT_EQ(a.dense.points[i].x, b.dense.points[i].x);
    EXPECT_EQ(a.dense.points[i].intensity, b.dense.points[i].intensity);
  }
}

// Runs `write` in a child process that dies by SIGKILL where the write calls its hook.
void KilledWhileWriting(const std::function<void()>& write) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    write();
    ::_exit(0);  // not reached when the hook kills the child
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
}

TEST_F(MapStoreTest, WhatIsWrittenIsRead) {
  const SessionMap map = TwoSessions(20, 1);
  WriteSessionMap(dir_, map);
  EXPECT_TRUE(IsSessionMapDir(dir_));
  ExpectEqual(map, ReadSessionMap(dir_));
}

TEST_F(MapStoreTest, ReplacingAMapLeavesOnlyTheNewOne) {
  WriteSessionMap(dir_, TwoSessions(20, 1));
  const SessionMap second = TwoSessions(7, 2);
  WriteSessionMap(dir_, second);
  ExpectEqual(second, ReadSessionMap(dir_));
  // map.yaml and one generation's three data files.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 4);
}

TEST_F(MapStoreTest, AWriteKilledBeforeItsManifestLeavesThePreviousMap) {
  const SessionMap first = TwoSessions(20, 1);
  WriteSessionMap(dir_, first);
  KilledWhileWriting([&] { WriteSessionMap(dir_, TwoSessions(9, 3), [] { ::raise(SIGKILL); }); });
  ExpectEqual(first, ReadSessionMap(dir_));
  // The next write clears what the killed one left.
  const SessionMap third = TwoSessions(4, 4);
  WriteSessionMap(dir_, third);
  ExpectEqual(third, ReadSessionMap(dir_));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 4);
}

TEST_F(MapStoreTest, AFolderThatIsNotAMapIsNotOverwritten) {
  fs::create_directories(dir_);
  std::ofstream(dir_ + "/notes.txt") << "mine\n";
  EXPECT_THROW(WriteSessionMap(dir_, TwoSessions(3, 1)), InputError);
  EXPECT_TRUE(fs::exists(dir_ + "/notes.txt"));
  EXPECT_FALSE(IsSessionMapDir(dir_));
  try {
    ReadSessionMap(dir_);
    FAIL() << "read a folder without map.yaml";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no map.yaml"), std::string::npos) << e.what();
  }
}

TEST_F(MapStoreTest, AnInconsistentMapIsNotWritten) {
  SessionMap map = TwoSessions(3, 1);
  map.edges.back().b = 999;
  EXPECT_THROW(WriteSessionMap(dir_, map), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir_));
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// The error ReadSessionMap gives, or "" when it reads the map.
std::string ReadError(const std::string& dir) {
  try {
    ReadSessionMap(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(MapStoreTest, ABadVersionIsAClearError) {
  WriteSessionMap(dir_, TwoSessions(3, 1));
  const std::string manifest = dir_ + "/map.yaml";
  std::string text = ReadText(manifest);
  const std::string current = "version: " + std::to_string(kMapFormatVersion);
  ASSERT_NE(text.find(current), std::string::npos) << text;
  text.replace(text.find(current), current.size(), "version: 7");
  WriteText(manifest, text);
  const std::string error = ReadError(dir_);
  EXPECT_NE(error.find("version: 7: this galio reads version " + std::to_string(kMapFormatVersion) +
                       " (the map is newer)"),
            std::string::npos)
      << error;
  // An older map (format 1, before the fixes' map positions) is named as older.
  text.replace(text.find("version: 7"), 10, "version: 1");
  WriteText(manifest, text);
  EXPECT_NE(ReadError(dir_).find("version: 1: this galio reads version"), std::string::npos);
}

TEST_F(MapStoreTest, TruncatedOrDamagedDataIsAClearError) {
  WriteSessionMap(dir_, TwoSessions(5, 1));
  const std::string keyframes = dir_ + "/keyframes.g1.bin";
  const std::string whole = ReadText(keyframes);
  WriteText(keyframes, whole.substr(0, whole.size() / 2));
  EXPECT_NE(ReadError(dir_).find("keyframes.g1.bin': checksum mismatch"), std::string::npos)
      << ReadError(dir_);
  std::string flipped = whole;
  flipped[flipped.size() / 3] ^= 0x20;
  WriteText(keyframes, flipped);
  EXPECT_NE(ReadError(dir_).find("checksum mismatch"), std::string::npos);
  WriteText(keyframes, whole);
  EXPECT_EQ(ReadError(dir_), "");
  fs::remove(dir_ + "/map.g1.pcd");
  EXPECT_NE(ReadError(dir_).find("files.dense: 'map.g1.pcd' is missing"), std::string::npos)
      << ReadError(dir_);
}

TEST_F(MapStoreTest, ABadFieldIsNamed) {
  WriteSessionMap(dir_, TwoSessions(3, 1));
  const std::string manifest = dir_ + "/map.yaml";
  const std::string good = ReadText(manifest);
  std::string text = good;
  text.replace(text.find("latitude: "), 10, "latitude: north");
  WriteText(manifest, text);
  EXPECT_NE(ReadError(dir_).find("georeference.latitude: not a valid value"), std::string::npos)
      << ReadError(dir_);
  text = good;
  text.replace(text.find("keyframes: 6"), 12, "keyframes: 5");
  WriteText(manifest, text);
  EXPECT_NE(ReadError(dir_).find("counts.keyframes: does not match the data files (6)"),
            std::string::npos)
      << ReadError(dir_);
  WriteText(manifest, good);
  const std::string fixes = dir_ + "/fixes.g1.csv";
  WriteText(fixes, ReadText(fixes) + "1,0.5,east,0,0,1,1,1\n");
  EXPECT_NE(ReadError(dir_).find("fixes.g1.csv': line 8: not a fix"), std::string::npos)
      << ReadError(dir_);
}

}  // namespace
}  // namespace galio
