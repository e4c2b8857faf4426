// The closed loop (closed_loop/closed_loop_run.h): the car steers on galio's estimate. Short
// drives on the industrial scene's first straight (the car leaves at 3 s and reaches about
// 90 m by 20 s).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "closed_loop/closed_loop_run.h"
#include "closed_loop/scenario.h"
#include "common/params.h"
#include "tests/cli_runner.h"

namespace galio {
namespace {

namespace fs = std::filesystem;

std::string Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("galio_closed_loop_" + name);
  fs::remove_all(dir);
  return dir.string();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// controller.csv as columns by name.
std::map<std::string, std::vector<double>> ReadController(const std::string& run) {
  std::ifstream in(run + "/controller.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (size_t i = 0; i < names.size() && std::getline(row, cell, ','); ++i) {
      columns[names[i]].push_back(std::atof(cell.c_str()));
    }
  }
  return columns;
}

DriveRequest Request(const std::string& out, double duration_s) {
  DriveRequest r;
  r.scene = "industrial";
  r.seed = 3;
  r.duration_s = duration_s;
  r.out_dir = out;
  r.quiet = true;
  r.write_map = false;
  return r;
}

void Set(DriveRequest* r, const std::string& key, const std::string& value) {
  ParamSet params = ParamSet::Of(&r->config);
  params.Set(key, value);
}

TEST(ClosedLoop, ReplayingTheRecordingGivesTheSameEstimate) {
  const std::string run = Scratch("replay_run"), rec = Scratch("replay_rec"),
                    est = Scratch("replay_est");
  DriveRequest r = Request(run, 24);  // past the GPS alignment (about 21 s)
  r.record_dir = rec;
  r.write_map = true;
  const DriveSummary s = RunClosedLoop(r, {});
  ASSERT_TRUE(s.gps_aligned);
  const test_cli::Result replay = test_cli::Galio("estimate " + rec + " --out " + est);
  ASSERT_EQ(replay.status, 0) << replay.output;
  for (const char* file : {"trajectory.tum", "trajectory_online.tum", "trajectory_odometry.tum",
                           "gps.csv", "loops.csv", "events.csv", "map.pcd", "origin.yaml"}) {
    const std::string a = ReadFile(run + "/" + file), b = ReadFile(est + "/" + file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == b) << file << " differs between the drive and its replay";
  }
  for (const std::string& dir : {run, rec, est}) fs::remove_all(dir);
}

TEST(ClosedLoop, ThreadsDoNotChangeTheDrive) {
  const std::string one = Scratch("threads_1"), two = Scratch("threads_2");
  DriveRequest r = Request(one, 8);
  r.threads = 1;
  RunClosedLoop(r, {});
  r.out_dir = two;
  r.threads = 2;
  RunClosedLoop(r, {});
  for (const char* file : {"truth.tum", "controller.csv", "trajectory_online.tum"}) {
    const std::string a = ReadFile(one + "/" + file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == ReadFile(two + "/" + file)) << file;
  }
  fs::remove_all(one);
  fs::remove_all(two);
}

// An estimate offset by a known amount moves the driven path by that amount the other way:
// the controller steers on the estimate, not on the truth.
TEST(ClosedLoop, TheCarSteersOnTheEstimate) {
  const std::string plain = Scratch("offset_0"), shifted = Scratch("offset_30");
  DriveRequest r = Request(plain, 20);
  RunClosedLoop(r, {});
  r.out_dir = shifted;
  Set(&r, "closed_loop.output_offset_m", "[0, 0.3, 0]");  // the car believes it is 0.3 m left
  RunClosedLoop(r, {});
  const auto a = ReadController(plain), b = ReadController(shifted);
  ASSERT_EQ(a.at("t").size(), b.at("t").size());
  // The last 5 s on the straight, the pursuit long settled (its time constant is about 1 s).
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < a.at("t").size(); ++i) {
    if (a.at("t")[i] < 15) continue;
    sum += b.at("true_now_y")[i] - a.at("true_now_y")[i];
    ++n;
  }
  ASSERT_GT(n, 400);
  // The estimate's own error is common to both drives (same seed); what differs is the
  // offset, less the pursuit's small steady-state error on a straight.
  EXPECT_NEAR(sum / n, -0.3, 0.03);
  fs::remove_all(plain);
  fs::remove_all(shifted);
}

TEST(ClosedLoop, TheControllerGetsThePoseOneLatencyLate) {
  for (const double latency : {0.02, 0.1}) {
    const std::string run = Scratch("latency");
    DriveRequest r = Request(run, 5);
    Set(&r, "closed_loop.latency_s", std::to_string(latency));
    RunClosedLoop(r, {});
    const auto c = ReadController(run);
    ASSERT_GT(c.at("t").size(), 100u);
    for (size_t i = 0; i < c.at("t").size(); ++i) {
      // The pose is the newest IMU sample (2.5 ms apart) at or before t - latency; the
      // columns are printed to 1 ms and 0.1 ms.
      const double delay = c.at("t")[i] - c.at("t_pose")[i];
      ASSERT_GE(delay, latency - 6e-4) << "row " << i;
      ASSERT_LE(delay, latency + 2.5e-3 + 6e-4) << "row " << i;
    }
    fs::remove_all(run);
  }
}

// An estimator that cannot register a revolution (gates too tight for any registration) is
// lost: the car brakes and never drives on it.
TEST(ClosedLoop, ALostEstimatorStopsTheCar) {
  const std::string run = Scratch("lost");
  DriveRequest r = Request(run, 20);
  Set(&r, "estimator.gate_translation_m", "0.01");
  Set(&r, "estimator.gate_rotation_deg", "0.01");
  Set(&r, "estimator.gate_growth_mps", "0");
  Set(&r, "estimator.gate_growth_deg_per_s", "0");
  const DriveSummary s = RunClosedLoop(r, {});
  EXPECT_TRUE(s.safe_stop);
  EXPECT_NE(s.safe_stop_reason.find("not registered"), std::string::npos) << s.safe_stop_reason;
  EXPECT_FALSE(s.completed);
  EXPECT_NE(s.ended_because.find("safe stop"), std::string::npos) << s.ended_because;
  EXPECT_LT(s.route_fraction, 0.01);
  // The drive ended stop_hold_s (2 s) after the car stood still, long before its 20 s.
  EXPECT_LT(s.simulated_s, s.safe_stop_t + 3.0 + 2.0);  // braking from speed, then the hold
  fs::remove_all(run);
}

TEST(ClosedLoop, ACausalityViolationIsAnErrorNamingTheKey) {
  DriveRequest r = Request(Scratch("acausal"), 5);
  Set(&r, "estimator.velocity_max_offset_s", "0.2");
  try {
    RunClosedLoop(r, {});
    FAIL() << "a processing time shorter than the velocity look-ahead was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("closed_loop.processing_s"), std::string::npos)
        << e.what();
  }
  r = Request(Scratch("acausal"), 5);
  Set(&r, "sim.vehicle.static_start_s", "1");
  try {
    RunClosedLoop(r, {});
    FAIL() << "a static start too short to initialise was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.vehicle.static_start_s"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(r.out_dir));
}

TEST(DriveCommand, BadInputExitsTwoNamingIt) {
  const test_cli::Result no_out = test_cli::Galio("drive --scene industrial");
  EXPECT_EQ(no_out.status, 2) << no_out.output;
  EXPECT_NE(no_out.output.find("--out"), std::string::npos) << no_out.output;
  const test_cli::Result bad_key =
      test_cli::Galio("drive --out " + Scratch("bad_key") + " --set closed_loop.latency=0.1");
  EXPECT_EQ(bad_key.status, 2) << bad_key.output;
  EXPECT_NE(bad_key.output.find("closed_loop.latency"), std::string::npos) << bad_key.output;
}

}  // namespace
}  // namespace galio

namespace galio {
namespace {

// A scenario must be able to fail: a scenario's criteria, with an estimator whose LiDAR is
// disabled (every return dropped as farther than 1.5 m), are missed, for the right reasons.
TEST(Scenario, ABrokenEstimatorFailsTheCriteriaItShould) {
  Scenario scenario =
      LoadScenario(std::string(GALIO_SOURCE_DIR) + "/scenarios/industrial-gps-jump.yaml");
  scenario.sets.push_back("estimator.features.image.max_range_m=1.5");
  DriveRequest r = ScenarioRequest(scenario);
  r.out_dir = Scratch("broken");
  r.quiet = true;
  const DriveSummary s = RunClosedLoop(r, {});
  EXPECT_FALSE(s.passed);
  bool completes = false;
  for (const std::string& c : s.failed_criteria) completes |= c.rfind("completes", 0) == 0;
  EXPECT_TRUE(completes) << "the drive should have missed `completes`";
  EXPECT_TRUE(s.safe_stop);
  EXPECT_FALSE(s.collision);
  // The verdict says so on disk too.
  const std::string verdict = ReadFile(r.out_dir + "/verdict.json");
  EXPECT_NE(verdict.find("\"pass\": false"), std::string::npos) << verdict;
  EXPECT_TRUE(fs::exists(r.out_dir + "/report.md"));
  fs::remove_all(r.out_dir);
}

TEST(DriveCommand, AScenarioThatMissesItsCriteriaExitsThree) {
  const std::string out = Scratch("exit3");
  const test_cli::Result r = test_cli::Galio(
      "drive " + std::string(GALIO_SOURCE_DIR) +
      "/scenarios/industrial-lidar-lost-long.yaml --quiet --out " + out +
      " --set closed_loop.max_estimate_age_s=60");  // it no longer stops: safe_stop missed
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("safe_stop"), std::string::npos) << r.output;
  fs::remove_all(out);
}

}  // namespace
}  // namespace galio

namespace galio {
namespace {

// The suite goes on past a failing and a broken scenario, and its JUnit XML says which was which.
TEST(DriveCommand, ASuiteRunsEveryScenarioAndWritesJunit) {
  const fs::path dir = Scratch("suite_files");
  fs::create_directories(dir);
  std::ofstream(dir / "a-passes.yaml")
      << "description: stands and leaves\nscene: block\nseed: 2\nduration_s: 6\n"
         "pass: {completes: true, no_collision: true}\n";
  std::ofstream(dir / "b-fails.yaml")
      << "description: cannot meet it\nscene: block\nseed: 2\nduration_s: 6\n"
         "pass: {route_fraction_min: 0.9}\n";
  std::ofstream(dir / "c-bad.yaml") << "description: a typo\nscene: block\nsede: 2\n";
  const std::string out = Scratch("suite_runs"), junit = Scratch("suite.xml");
  const test_cli::Result r =
      test_cli::Galio("drive --suite " + dir.string() + " --out " + out + " --junit " + junit);
  EXPECT_EQ(r.status, 2) << r.output;  // bad input outranks a missed criterion
  EXPECT_NE(r.output.find("3 scenarios, 1 passed, 1 failed, 1 errors"), std::string::npos)
      << r.output;
  const std::string xml = ReadFile(junit);
  EXPECT_NE(xml.find("tests=\"3\" failures=\"1\" errors=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("route_fraction_min"), std::string::npos) << xml;
  EXPECT_NE(xml.find("sede"), std::string::npos) << xml;
  EXPECT_TRUE(fs::exists(out + "/a-passes/verdict.json"));
  for (const std::string& p : {dir.string(), out, junit}) fs::remove_all(p);
}

}  // namespace
}  // namespace galio
