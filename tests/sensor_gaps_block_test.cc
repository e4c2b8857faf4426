// Sensor gaps on a `block` drive, end to end through `galio estimate`: an IMU gap of 0.105 s
// (bridged) and one of 2 s (a LiDAR-only stretch), 0.5 s of missing revolutions and a 10 s GPS
// outage. The run completes, events.csv has each fault with what was done, and the error stays
// within a bound of the clean run's that follows from the gaps.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/files/tum_io.h"
#include "evaluation/trajectory_metrics.h"
#include "sim/simulation.h"
#include "tests/cli_runner.h"

namespace galio {
namespace {
namespace fs = std::filesystem;

std::vector<std::string> Lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void WriteLines(const fs::path& file, const std::vector<std::string>& lines) {
  std::ofstream out(file);
  for (const std::string& l : lines) out << l << "\n";
}

double FirstNumber(const std::string& line) { return std::stod(line.substr(0, line.find(','))); }

// The clean dataset copied with the faults cut out of its files.
void InjectFaults(const fs::path& clean, const fs::path& faulty) {
  fs::copy(clean, faulty, fs::copy_options::recursive);
  // IMU: nothing in (11.995, 12.1), 41 samples: the revolution over [12.0, 12.1] lies wholly
  // inside (as one midpoint step its covariance was singular: the run died), nor in (22, 24).
  std::vector<std::string> imu, lines = Lines(clean / "imu.csv");
  for (size_t i = 0; i < lines.size(); ++i) {
    const double t = i == 0 ? -1 : FirstNumber(lines[i]);
    if (!((t > 11.995 && t < 12.1) || (t > 22.0 && t < 24.0))) imu.push_back(lines[i]);
  }
  WriteLines(faulty / "imu.csv", imu);
  // LiDAR: the revolutions starting in [30, 30.5) are missing (their files stay unread).
  std::vector<std::string> index;
  lines = Lines(clean / "lidar" / "index.csv");
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    const double t_start = i == 0 ? -1 : std::stod(l.substr(l.find(',') + 1));
    if (!(t_start >= 30.0 && t_start < 30.5)) index.push_back(l);
  }
  WriteLines(faulty / "lidar" / "index.csv", index);
  // GPS: no sentence stamped 02:00:14 to 02:00:23 (the drive starts at 02:00:00).
  std::vector<std::string> nmea;
  const std::regex stamp(",0200(\\d\\d)\\.\\d\\d,");
  for (const std::string& l : Lines(clean / "gnss.nmea")) {
    std::smatch m;
    const bool out =
        std::regex_search(l, m, stamp) && std::stoi(m[1]) >= 14 && std::stoi(m[1]) < 24;
    if (!out) nmea.push_back(l);
  }
  WriteLines(faulty / "gnss.nmea", nmea);
}

double Se3MeanError(const fs::path& truth, const fs::path& estimate) {
  EvaluationConfig ec;
  ec.alignment = AlignmentMode::kSe3;
  return EvaluateTrajectory(ReadTum(truth.string()), ReadTum(estimate.string()), ec)
      .position_error_m.mean;
}

struct EventRow {
  double t, duration;
  std::string kind, action;
};

std::vector<EventRow> ReadEvents(const fs::path& file) {
  std::vector<std::string> lines = Lines(file);
  EXPECT_FALSE(lines.empty());
  if (lines.empty()) return {};
  EXPECT_EQ(lines[0], "t,kind,duration_s,action,detail");
  std::vector<EventRow> rows;
  for (size_t i = 1; i < lines.size(); ++i) {
    std::stringstream ss(lines[i]);
    std::string t, kind, duration, action;
    std::getline(ss, t, ',');
    std::getline(ss, kind, ',');
    std::getline(ss, duration, ',');
    std::getline(ss, action, ',');
    rows.push_back({std::stod(t), std::stod(duration), kind, action});
  }
  return rows;
}

TEST(SensorGapsBlock, GapsAreBridgedReportedAndCostLittle) {
  const fs::path dir =
      fs::temp_directory_path() / ("galio_sensor_gaps_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  SimulationRequest request;
  request.scene = "block";
  request.seed = 4;
  request.duration_s = 40;  // 3 s static start, then ~190 m around the block
  request.render = false;
  request.out_dir = (dir / "clean").string();
  request.threads = 2;
  RunSimulation(request, nullptr);
  InjectFaults(dir / "clean", dir / "faulty");

  const test_cli::Result clean = test_cli::Galio("estimate " + (dir / "clean").string() +
                                                 " --out " + (dir / "run_clean").string());
  ASSERT_EQ(clean.status, 0) << clean.output;
  EXPECT_NE(clean.output.find("events: none"), std::string::npos) << clean.output;
  EXPECT_EQ(Lines(dir / "run_clean" / "events.csv"),
            std::vector<std::string>{"t,kind,duration_s,action,detail"});
  const test_cli::Result faulty = test_cli::Galio("estimate " + (dir / "faulty").string() +
                                                  " --out " + (dir / "run_faulty").string());
  ASSERT_EQ(faulty.status, 0) << faulty.output;
  EXPECT_NE(faulty.output.find("events: 1 gps_outage, 2 imu_gap, 1 lidar_gap"), std::string::npos)
      << faulty.output;
  EXPECT_NE(faulty.output.find("imu_gap at t = 22.000 s for 2.000 s: lidar_only"),
            std::string::npos)
      << faulty.output;

  const std::vector<EventRow> events = ReadEvents(dir / "run_faulty" / "events.csv");
  ASSERT_EQ(events.size(), 4u);
  auto expect = [&](size_t i, const char* kind, double t, double duration, const char* action) {
    EXPECT_EQ(events[i].kind, kind) << i;
    EXPECT_NEAR(events[i].t, t, 0.01) << i;
    EXPECT_NEAR(events[i].duration, duration, 0.01) << i;
    EXPECT_EQ(events[i].action, action) << i;
  };
  expect(0, "imu_gap", 11.995, 0.105, "bridged");
  // Fixes at 13 s and 24 s: 11 s without one.
  expect(1, "gps_outage", 13.0, 11.0, "odometry_only");
  expect(2, "imu_gap", 22.0, 2.0, "lidar_only");
  // Revolutions up to the one ending at 30.0 s, then from 30.5 s.
  expect(3, "lidar_gap", 30.0, 0.5, "imu_dead_reckoning");

  // The bound. The 0.1 s bridge predicts to its position sigma, 1.6 cm (sensor_gaps_test);
  // the LiDAR carries the 2 s stretch, drifting like LiDAR-only odometry, about 1 % of the
  // 10 m driven; the 0.5 s LiDAR gap is IMU dead reckoning, 1-2 cm. Against the truth after an
  // SE(3) alignment each shifts the rest of the drive by at most that: 15 cm together.
  const double e_clean =
      Se3MeanError(dir / "clean" / "ground_truth.tum", dir / "run_clean" / "trajectory.tum");
  const double e_faulty =
      Se3MeanError(dir / "clean" / "ground_truth.tum", dir / "run_faulty" / "trajectory.tum");
  const double o_clean = Se3MeanError(dir / "clean" / "ground_truth.tum",
                                      dir / "run_clean" / "trajectory_odometry.tum");
  const double o_faulty = Se3MeanError(dir / "clean" / "ground_truth.tum",
                                       dir / "run_faulty" / "trajectory_odometry.tum");
  std::printf("SE(3) mean error: clean %.3f m, with the gaps %.3f m; odometry %.3f, %.3f m\n",
              e_clean, e_faulty, o_clean, o_faulty);
  EXPECT_LT(e_faulty, e_clean + 0.15);
  EXPECT_LT(o_faulty, o_clean + 0.15);
  fs::remove_all(dir);
}

EvaluationResult Se3Errors(const fs::path& truth, const fs::path& estimate) {
  EvaluationConfig ec;
  ec.alignment = AlignmentMode::kSe3;
  return EvaluateTrajectory(ReadTum(truth.string()), ReadTum(estimate.string()), ec);
}

TEST(SensorGapsBlock, AMovingStartRestartsItsBootstrapAfterAnImuGap) {
  const fs::path dir =
      fs::temp_directory_path() / ("galio_bootstrap_gaps_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  SimulationRequest request;
  request.scene = "block";
  request.seed = 4;
  request.duration_s = 15;
  request.config.vehicle.static_start_s = 0;  // pulls away at t = 0: a moving start
  request.render = false;
  request.out_dir = (dir / "clean").string();
  request.threads = 2;
  RunSimulation(request, nullptr);
  // The first revolution with a second of IMU behind it ends at 1.0 s; the bootstrap's gravity
  // window then runs from 1.1 to 1.9 s. No IMU in (1.32, 1.77), 0.45 s (bridged after
  // initialisation): the window restarts after it, from 1.8 to 2.6 s, where (2.30, 2.36) is
  // short enough to bridge (gaps.bootstrap_bridge_max_s, 0.1 s).
  fs::copy(dir / "clean", dir / "faulty", fs::copy_options::recursive);
  std::vector<std::string> imu, lines = Lines(dir / "clean" / "imu.csv");
  for (size_t i = 0; i < lines.size(); ++i) {
    const double t = i == 0 ? -1 : FirstNumber(lines[i]);
    if (!((t > 1.32 && t < 1.77) || (t > 2.30 && t < 2.36))) imu.push_back(lines[i]);
  }
  WriteLines(dir / "faulty" / "imu.csv", imu);

  for (const char* name : {"clean", "faulty"}) {
    const test_cli::Result r =
        test_cli::Galio("estimate " + (dir / name).string() + " --no-gps --no-map --out " +
                        (dir / (std::string("run_") + name)).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  EXPECT_EQ(Lines(dir / "run_clean" / "events.csv"),
            std::vector<std::string>{"t,kind,duration_s,action,detail"});
  const std::vector<EventRow> events = ReadEvents(dir / "run_faulty" / "events.csv");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, "imu_gap");
  EXPECT_NEAR(events[0].t, 1.32, 0.01);
  EXPECT_NEAR(events[0].duration, 0.45, 0.01);
  EXPECT_EQ(events[0].action, "bootstrap_restarted");
  EXPECT_EQ(events[1].kind, "imu_gap");
  EXPECT_NEAR(events[1].t, 2.30, 0.01);
  EXPECT_EQ(events[1].action, "bridged");

  const fs::path truth = dir / "clean" / "ground_truth.tum";
  const EvaluationResult clean = Se3Errors(truth, dir / "run_clean" / "trajectory.tum");
  const EvaluationResult faulty = Se3Errors(truth, dir / "run_faulty" / "trajectory.tum");
  std::printf(
      "SE(3) error: clean mean %.4f m, max rotation %.3f deg; with the gaps %.4f m, "
      "%.3f deg\n",
      clean.position_error_m.mean, clean.rotation_error_deg.max, faulty.position_error_m.mean,
      faulty.rotation_error_deg.max);
  // The restart leaves 0.7 s more to the LiDAR alone at about 4 m/s: at LiDAR-only odometry's
  // 1 % of the distance, 3 cm at most, moving the rest of the drive by no more after the
  // alignment.
  EXPECT_LT(faulty.position_error_m.mean, clean.position_error_m.mean + 0.03);
  // The bootstrap's revolutions, reported in the frame before levelling, are turned with the
  // map when it is levelled (frame_change): the initial attitude from a moving IMU's mean
  // specific force was 6 deg off here.
  EXPECT_LT(faulty.rotation_error_deg.max, 0.5);
  EXPECT_LT(clean.rotation_error_deg.max, 0.5);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace galio
