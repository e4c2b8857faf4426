// Scenario files (closed_loop/scenario.h), the devices' faults (sim/device_faults.h) and the
// suite's JUnit XML (closed_loop/junit_xml.h).
#include "closed_loop/scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "closed_loop/junit_xml.h"
#include "common/local_enu.h"
#include "common/params.h"
#include "sim/device_faults.h"
#include "sim/path_follower.h"

namespace galio {
namespace {

namespace fs = std::filesystem;

std::string WriteScenario(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / ("galio_scenario_" + name + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

// The message of the ConfigError that loading `text` throws ("" when it loads).
std::string LoadError(const std::string& name, const std::string& text) {
  const std::string file = WriteScenario(name, text);
  try {
    LoadScenario(file);
  } catch (const ConfigError& e) {
    fs::remove(file);
    return e.what();
  }
  fs::remove(file);
  return "";
}

TEST(Scenario, EveryScenarioOfTheSuiteLoads) {
  int n = 0;
  for (const fs::directory_entry& e :
       fs::directory_iterator(std::string(GALIO_SOURCE_DIR) + "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    const Scenario s = LoadScenario(e.path().string());
    EXPECT_FALSE(s.description.empty()) << e.path();
    EXPECT_FALSE(s.name.empty());
    ++n;
  }
  EXPECT_GE(n, 14);
}

TEST(Scenario, ReadsTheDriveTheFaultsAndTheCriteria) {
  const std::string file = WriteScenario("full", R"(
description: a test
scene: industrial
seed: 4
duration_s: 50
speed_kmh: 25
set: {closed_loop.latency_s: 0.05}
traffic:
  - {name: t, along_route: {from_m: 10, to_m: 60, offset_m: 3.5}, closed: false, speed_mps: 4}
faults:
  - {type: gps_jump, t0_s: 20, duration_s: 10, jump_m: 80, bearing_deg: 90}
  - {type: imu_bias_step, t0_s: 30, gyro_dps: [0, 0, 0.1]}
  - {type: extrinsic_error, rotation_deg: 0.5, axis: pitch}
pass: {completes: true, cross_track_max_m: 0.5}
)");
  const Scenario s = LoadScenario(file);
  EXPECT_EQ(s.scene, "industrial");
  EXPECT_EQ(s.seed, 4u);
  EXPECT_DOUBLE_EQ(s.duration_s, 50);
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_EQ(s.faults[0].kind, DeviceFaultKind::kGpsJump);
  EXPECT_DOUBLE_EQ(s.faults[0].jump_m, 80);
  EXPECT_EQ(s.faults[1].kind, DeviceFaultKind::kImuBiasStep);
  ASSERT_TRUE(s.extrinsic_error);
  EXPECT_EQ(s.extrinsic_error->axis, ErrorAxis::kPitch);
  EXPECT_TRUE(s.pass.completes && *s.pass.completes);
  EXPECT_TRUE(s.pass.cross_track_max_m && *s.pass.cross_track_max_m == 0.5);
  EXPECT_FALSE(s.pass.no_collision);
  const Scene scene = ScenarioScene(s);
  ASSERT_FALSE(scene.movers.empty());
  EXPECT_EQ(scene.movers.back().name, "t");
  EXPECT_GE(scene.movers.back().path.size(), 10u);
  fs::remove(file);
}

TEST(Scenario, ABadKeyIsAnErrorNamingTheFileAndTheKey) {
  const std::string e = LoadError("bad_key", "scene: industrial\nduraton_s: 10\n");
  EXPECT_NE(e.find("galio_scenario_bad_key.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("duraton_s"), std::string::npos) << e;
  const std::string fault_key =
      LoadError("bad_fault_key",
                "scene: industrial\nduration_s: 30\nfaults:\n"
                "  - {type: gps_outage, t0_s: 5, duration_s: 5, jump_m: 3}\n");
  EXPECT_NE(fault_key.find("faults[0].jump_m"), std::string::npos) << fault_key;
  const std::string type = LoadError(
      "bad_type", "scene: industrial\nfaults:\n  - {type: gps_hiccup, t0_s: 5, duration_s: 5}\n");
  EXPECT_NE(type.find("gps_hiccup"), std::string::npos) << type;
  const std::string param =
      LoadError("bad_param", "scene: industrial\nset: {estimator.no_such_key: 1}\n");
  EXPECT_NE(param.find("estimator.no_such_key"), std::string::npos) << param;
  const std::string range =
      LoadError("bad_range",
                "scene: industrial\nfaults:\n"
                "  - {type: lidar_packet_loss, t0_s: 5, duration_s: 5, probability: 2}\n");
  EXPECT_NE(range.find("faults[0].probability"), std::string::npos) << range;
}

TEST(Scenario, AFaultOutsideTheDriveIsAnError) {
  const std::string late = LoadError("late",
                                     "scene: industrial\nduration_s: 30\nfaults:\n"
                                     "  - {type: gps_outage, t0_s: 40, duration_s: 5}\n");
  EXPECT_NE(late.find("faults[0].t0_s"), std::string::npos) << late;
  const std::string past = LoadError("past",
                                     "scene: industrial\nduration_s: 30\nfaults:\n"
                                     "  - {type: gps_outage, t0_s: 20, duration_s: 20}\n");
  EXPECT_NE(past.find("faults[0].duration_s"), std::string::npos) << past;
  // The whole route lasts a few minutes, not an hour.
  const std::string whole = LoadError(
      "whole", "scene: industrial\nfaults:\n  - {type: imu_gap, t0_s: 3600, duration_s: 1}\n");
  EXPECT_NE(whole.find("faults[0].t0_s"), std::string::npos) << whole;
}

GpsEpoch ValidEpoch(double t, const LocalEnu& origin) {
  GpsEpoch e;
  e.t = t;
  e.valid = true;
  e.antenna_fix_enu = Eigen::Vector3d(10, 20, 1);
  const Eigen::Vector3d lla = origin.ToGeodetic(e.antenna_fix_enu);
  e.fix.latitude = lla.x();
  e.fix.longitude = lla.y();
  e.fix.quality = 1;
  return e;
}

TEST(DeviceFaults, GpsFaultsMoveDropOrInvalidateTheFixes) {
  const LocalEnu origin(53.5, 9.9, 30);
  DeviceFault jump;
  jump.kind = DeviceFaultKind::kGpsJump;
  jump.t0_s = 10;
  jump.duration_s = 5;
  jump.jump_m = 80;
  jump.bearing_deg = 90;  // east
  DeviceFault outage = jump;
  outage.kind = DeviceFaultKind::kGpsOutage;
  outage.t0_s = 20;
  DeviceFault no_fix = jump;
  no_fix.kind = DeviceFaultKind::kGpsNoFix;
  no_fix.t0_s = 30;
  const DeviceFaults faults({jump, outage, no_fix}, 1);

  GpsEpoch before = ValidEpoch(9, origin);
  ASSERT_TRUE(faults.ApplyGnss(origin, &before));
  EXPECT_TRUE(before.antenna_fix_enu.isApprox(Eigen::Vector3d(10, 20, 1)));
  GpsEpoch during = ValidEpoch(12, origin);
  ASSERT_TRUE(faults.ApplyGnss(origin, &during));
  const Eigen::Vector3d moved = origin.ToEnu(during.fix.latitude, during.fix.longitude, 1);
  EXPECT_NEAR(moved.x(), 90, 1e-3);  // 80 m east, in the position the NMEA will carry
  EXPECT_NEAR(moved.y(), 20, 1e-3);
  GpsEpoch after = ValidEpoch(15, origin);  // [t0, t0 + duration): over at 15 s
  ASSERT_TRUE(faults.ApplyGnss(origin, &after));
  EXPECT_NEAR(after.antenna_fix_enu.x(), 10, 1e-9);
  GpsEpoch tunnel = ValidEpoch(21, origin);
  EXPECT_FALSE(faults.ApplyGnss(origin, &tunnel));
  GpsEpoch invalid = ValidEpoch(31, origin);
  ASSERT_TRUE(faults.ApplyGnss(origin, &invalid));
  EXPECT_FALSE(invalid.valid);
  EXPECT_EQ(invalid.fix.quality, 0);
}

TEST(DeviceFaults, ARampGrowsToItsCap) {
  const LocalEnu origin(53.5, 9.9, 30);
  DeviceFault ramp;
  ramp.kind = DeviceFaultKind::kGpsRamp;
  ramp.t0_s = 10;
  ramp.duration_s = 100;
  ramp.ramp_mps = 0.5;
  ramp.ramp_max_m = 20;
  ramp.bearing_deg = 0;  // north
  const DeviceFaults faults({ramp}, 1);
  for (const auto& [t, north] : {std::pair{20.0, 25.0}, std::pair{50.0, 40.0}}) {
    GpsEpoch e = ValidEpoch(t, origin);
    ASSERT_TRUE(faults.ApplyGnss(origin, &e));
    EXPECT_NEAR(e.antenna_fix_enu.y(), north, 1e-9) << t;
  }
}

TEST(DeviceFaults, ImuGapDropsAndBiasStepAdds) {
  DeviceFault gap;
  gap.kind = DeviceFaultKind::kImuGap;
  gap.t0_s = 1;
  gap.duration_s = 0.5;
  DeviceFault step;
  step.kind = DeviceFaultKind::kImuBiasStep;
  step.t0_s = 2;  // duration 0: to the end
  step.gyro_step_dps = Eigen::Vector3d(0, 0, 0.1);
  step.accel_step_mps2 = Eigen::Vector3d(0.05, 0, 0);
  const DeviceFaults faults({gap, step}, 1);
  ImuSample s;
  s.t = 1.2;
  EXPECT_FALSE(faults.ApplyImu(&s));
  s.t = 1.5;
  EXPECT_TRUE(faults.ApplyImu(&s));
  EXPECT_TRUE(s.gyro.isZero());
  s.t = 100;
  EXPECT_TRUE(faults.ApplyImu(&s));
  EXPECT_NEAR(s.gyro.z(), 0.1 * M_PI / 180, 1e-15);
  EXPECT_NEAR(s.accel.x(), 0.05, 1e-15);
}

TEST(DeviceFaults, PacketLossDropsWholePacketsAtItsRate) {
  DeviceFault loss;
  loss.kind = DeviceFaultKind::kLidarPacketLoss;
  loss.t0_s = 0;
  loss.duration_s = 100;
  loss.loss_probability = 0.1;
  DeviceFault blackout = loss;
  blackout.kind = DeviceFaultKind::kLidarBlackout;
  blackout.t0_s = 50;
  const DeviceFaults faults({loss, blackout}, 7);
  // 10 revolutions of 16 returns per firing sequence.
  size_t kept = 0, total = 0;
  for (int k = 0; k < 10; ++k) {
    LidarScan scan;
    scan.t_start = 0.1 * k;
    for (int seq = 0; seq < 1800; ++seq) {
      for (int laser = 0; laser < 16; ++laser) {
        LidarPoint p;
        p.time = static_cast<float>(seq * 55.296e-6 + laser * 2.304e-6);
        scan.points.push_back(p);
      }
    }
    total += scan.points.size();
    ASSERT_TRUE(faults.ApplyLidar(k, &scan));
    kept += scan.points.size();
    // Whole packets go: each packet (24 sequences of 16 returns) is kept whole or not at all.
    std::map<int, int> per_packet;
    for (const LidarPoint& p : scan.points) {
      ++per_packet[static_cast<int>((p.time + 1e-6) / (24 * 55.296e-6))];
    }
    for (const auto& [packet, n] : per_packet) {
      EXPECT_EQ(n, packet == 1800 / 24 ? (1800 % 24) * 16 : 24 * 16) << packet;
    }
  }
  const double lost = 1.0 - static_cast<double>(kept) / total;
  // 750 packets: the binomial sigma of the share lost is 0.011.
  EXPECT_NEAR(lost, 0.1, 0.035);
  LidarScan dark;
  dark.t_start = 50.5;
  EXPECT_FALSE(faults.ApplyLidar(505, &dark));
}

TEST(JunitXml, CountsEscapesAndReportsEachCase) {
  std::vector<SuiteCase> cases(3);
  cases[0] = {"clean", "closed_loop.industrial", 12.5, SuiteCase::Outcome::kPass, "", "PASS"};
  cases[1] = {"jump <80 m>",
              "closed_loop.industrial",
              3.0,
              SuiteCase::Outcome::kFail,
              "cross_track_max_m: 0.7 (<= 0.5) & more",
              ""};
  cases[2] = {"bad", "closed_loop", 0.0, SuiteCase::Outcome::kError, "file \"x\": no", ""};
  const std::string xml = JunitXml("suite", cases);
  EXPECT_NE(xml.find("tests=\"3\" failures=\"1\" errors=\"1\" time=\"15.500\""), std::string::npos)
      << xml;
  EXPECT_NE(xml.find("name=\"jump &lt;80 m&gt;\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure message=\"cross_track_max_m: 0.7 (&lt;= 0.5) &amp; more\">"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<error message=\"file &quot;x&quot;: no\">"), std::string::npos) << xml;
  EXPECT_EQ(XmlEscape(std::string("a\x01") + "b"), "ab");
}

}  // namespace
}  // namespace galio

namespace galio {
namespace {

TEST(Scenario, LapsRepeatTheRoute) {
  const std::string file = WriteScenario("laps", "description: twice\nscene: block\nlaps: 2\n");
  const Scenario s = LoadScenario(file);
  const Scene once = LoadScene("block", s.seed), twice = ScenarioScene(s);
  EXPECT_EQ(twice.route.waypoints.size(), 2 * once.route.waypoints.size());
  EXPECT_NEAR(twice.route.Length(), 2 * once.route.Length(), 1e-6);
  fs::remove(file);
}

}  // namespace
}  // namespace galio

namespace galio {
namespace {

TEST(Scenario, ASpeedProfileSlowsThePathWhereItSays) {
  const std::string file =
      WriteScenario("zones",
                    "description: slow\nscene: industrial\nduration_s: 30\n"
                    "speed_profile: [{from_m: 50, to_m: 100, speed_kmh: 9}]\n");
  const Scenario s = LoadScenario(file);
  const Scene scene = ScenarioScene(s);
  ASSERT_EQ(scene.route.speed_zones.size(), 1u);
  const ReferencePath path(scene.route, scene.route.speed_kmh / 3.6, PathFollowerConfig());
  EXPECT_NEAR(path.Speed(75), 2.5, 1e-9);                           // 9 km/h inside the zone
  EXPECT_NEAR(path.Speed(150), scene.route.speed_kmh / 3.6, 1e-9);  // cruise on the straight after
  EXPECT_LT(path.Speed(45), scene.route.speed_kmh / 3.6);           // braking into it
  fs::remove(file);
}

}  // namespace
}  // namespace galio
