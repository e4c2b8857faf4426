// `galio sweep` (sweep/): the spec's checks, the points it expands to, and a sweep of short
// runs through the local executor against the same runs made one by one, resumed after an
// interruption.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/params.h"
#include "sweep/sweep_report.h"
#include "sweep/sweep_results.h"
#include "sweep/sweep_runs.h"
#include "sweep/sweep_spec.h"
#include "tests/cli_runner.h"
#include "tests/slurm_cluster.h"

namespace galio {
namespace {

namespace fs = std::filesystem;

std::string Scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("galio_sweep_" + name);
  fs::remove_all(p);
  return p.string();
}

std::string Spec(const std::string& name, const std::string& text) {
  const std::string path = Scratch(name) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

std::string SpecError(const std::string& text) {
  const std::string path = Spec("bad", text);
  try {
    LoadSweepSpec(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// runs.csv without the wall time and memory columns (the last two), which vary run to run.
std::string Measured(const std::string& runs_csv) {
  std::istringstream in(ReadFile(runs_csv));
  std::string out;
  for (std::string line; std::getline(in, line);) {
    for (int i = 0; i < 2; ++i) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

TEST(SweepSpec, ExpandsRangesTiesAndTheGrid) {
  const SweepSpec s = LoadSweepSpec(Spec("grid", R"(
scenes: [industrial, block]
seeds: 2
axes:
  sim.imu.gyro_noise_density: {log: [0.0001, 0.0016, 5]}
  estimator.imu.gyro_noise_density: {tied_to: sim.imu.gyro_noise_density, factor: 2}
  sim.lidar.rpm: {linear: [300, 1200, 4]}
)"));
  ASSERT_EQ(s.axes.size(), 3u);
  EXPECT_NEAR(s.axes[0].values[2], 0.0004, 1e-12);  // geometric
  EXPECT_NEAR(s.axes[2].values[1], 600, 1e-9);
  const std::vector<SweepRun> runs = ExpandRuns(s);
  ASSERT_EQ(runs.size(), 5u * 4 * 2 * 2);
  std::set<std::string> ids;
  for (const SweepRun& r : runs) {
    ids.insert(r.id);
    EXPECT_DOUBLE_EQ(r.values[1], 2 * r.values[0]);
  }
  EXPECT_EQ(ids.size(), runs.size());
  const std::vector<std::string> args = DriveArguments(s, runs[3]);
  const std::string joined = [&] {
    std::string j;
    for (const std::string& a : args) j += a + " ";
    return j;
  }();
  EXPECT_NE(joined.find("--set closed_loop.pose=truth"), std::string::npos) << joined;
  EXPECT_NE(joined.find("--set sim.lidar.rpm="), std::string::npos) << joined;
}

TEST(SweepSpec, LatinHypercubeCoversEachAxisOnce) {
  const SweepSpec s = LoadSweepSpec(Spec("lhs", R"(
seeds: [1]
points: {random: 10, seed: 3}
axes:
  sim.imu.accel_noise_density: {linear: [0.001, 0.01, 10]}
  sim.lidar.rpm: {linear: [300, 1200, 10]}
)"));
  const std::vector<SweepRun> runs = ExpandRuns(s);
  ASSERT_EQ(runs.size(), 10u);
  for (size_t a = 0; a < 2; ++a) {
    std::set<double> seen;
    for (const SweepRun& r : runs) seen.insert(r.values[a]);
    EXPECT_EQ(seen.size(), 10u) << "one sample per stratum of axis " << a;
  }
}

TEST(SweepSpec, BadSpecsAreErrorsNamingTheKey) {
  EXPECT_NE(SpecError("axes: {sim.imu.no_such: {values: [1]}}\n").find("sim.imu.no_such"),
            std::string::npos);
  EXPECT_NE(SpecError("axes: {sim.lidar.rpm: {values: [100]}}\n").find("axes.sim.lidar.rpm"),
            std::string::npos);  // out of [300, 1200]
  EXPECT_NE(SpecError("axes: {sim.lidar.rpm: {values: []}}\n").find("non-empty"),
            std::string::npos);
  EXPECT_NE(SpecError("seeds: [1]\n").find("at least one axis"), std::string::npos);
  EXPECT_NE(SpecError("axes: {sim.lidar.rpm: {values: [600]}}\nmetrcs: [p99_ms]\n").find("metrcs"),
            std::string::npos);
  EXPECT_NE(SpecError("axes: {sim.lidar.rpm: {values: [600]}}\nmetrics: [speed]\n").find("speed"),
            std::string::npos);
  EXPECT_NE(SpecError("axes: {a.b: {tied_to: sim.lidar.rpm}}\n").find("no axis"),
            std::string::npos);
}

TEST(SweepResults, QuantilesInterpolateAsNumpy) {
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4, 5}, 0.1), 1.4);
  EXPECT_DOUBLE_EQ(Quantile({std::nan(""), 7.0}, 0.9), 7.0);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
}

// Eight short runs (2 values x 2 seeds x 2 scenes) on two jobs, and the same runs made one by
// one with `galio drive`: the same metrics. Then an interrupted sweep, resumed, gives the same
// runs.csv, and a finished one is not made again.
class SweepRunsTest : public ::testing::Test {
 protected:
  static constexpr const char* kSpec = R"(
description: the test sweep
scenes: [industrial, block]
seeds: [1, 2]
duration_s: 6
run: estimate_no_gps
axes:
  sim.lidar.range_noise_m: {values: [0.01, 0.05]}
metrics: [ape_se3_mean_m, ape_se3_max_m, diverged, gps_used]  # no timing: it varies
)";
};

TEST_F(SweepRunsTest, TheLocalExecutorGivesTheRunsMadeOneByOne) {
  const std::string spec = Spec("eight", kSpec), out = Scratch("eight_out");
  const test_cli::Result r = test_cli::Galio("sweep " + spec + " --out " + out + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.output;
  const SweepSpec s = LoadSweepSpec(spec);
  const std::vector<SweepRun> runs = ExpandRuns(s);
  ASSERT_EQ(runs.size(), 8u);
  for (const SweepRun& run : {runs[1], runs[6]}) {
    const std::string one = Scratch("one_" + run.id);
    std::string args;
    for (const std::string& a : DriveArguments(s, run)) args += "'" + a + "' ";
    const test_cli::Result d = test_cli::Galio(args + "--out " + one);
    ASSERT_EQ(d.status, 0) << d.output;
    const auto direct = ReadDriveMetrics(one + "/drive.json", s.diverged_m);
    const std::optional<RunResult> swept = ReadRunResult(out + "/runs/" + run.id + "/result.yaml");
    ASSERT_TRUE(swept) << run.id;
    for (const char* m : {"ape_se3_mean_m", "ape_se3_max_m", "diverged", "ape_enu_mean_m"}) {
      EXPECT_EQ(direct.at(m), swept->metrics.at(m)) << run.id << " " << m;
    }
    fs::remove_all(one);
  }
  const std::string csv = ReadFile(out + "/runs.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9) << csv;
  EXPECT_TRUE(fs::exists(out + "/summary.csv"));
  EXPECT_TRUE(fs::exists(out + "/report.md"));
  EXPECT_TRUE(fs::exists(out + "/figures/ape_se3_mean_m-vs-sim.lidar.range_noise_m.png"));
  // No run's files are kept without --keep: only the result files.
  EXPECT_FALSE(fs::exists(out + "/runs/" + runs[0].id + "/run"));

  // The same command again: nothing to run, the same table.
  const std::string before = Measured(out + "/runs.csv");
  const test_cli::Result again = test_cli::Galio("sweep " + spec + " --out " + out);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("8 finished before, 0 to run"), std::string::npos) << again.output;
  EXPECT_EQ(Measured(out + "/runs.csv"), before);

  // Interrupted after its first result, then resumed: the same table.
  const std::string cut = Scratch("cut_out");
  const pid_t pid = fork();
  if (pid == 0) {
    execl(GALIO_BINARY, GALIO_BINARY, "sweep", spec.c_str(), "--out", cut.c_str(), "--jobs", "1",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(cut + "/runs.csv") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_NE(Measured(cut + "/runs.csv"), before) << "the sweep was not cut short";
  const test_cli::Result resumed = test_cli::Galio("sweep " + spec + " --out " + cut);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(Measured(cut + "/runs.csv"), before);
  for (const std::string& p : {spec, out, cut}) fs::remove_all(p);
}

TEST(SweepCommand, AnotherSpecInTheSameFolderIsRefused) {
  const std::string out = Scratch("mixed_out");
  fs::create_directories(out);
  std::ofstream(out + "/spec.yaml") << "axes: {sim.lidar.rpm: {values: [600]}}\n";
  const std::string spec = Spec("mixed", "axes: {sim.lidar.rpm: {values: [900]}}\n");
  const test_cli::Result r = test_cli::Galio("sweep " + spec + " --out " + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("another sweep"), std::string::npos) << r.output;
  fs::remove_all(out);
  fs::remove(spec);
}

}  // namespace
}  // namespace galio

namespace galio {
namespace {

TEST(SweepReport, TwoFreeAxesGetAHeatMapPerMetricAndScene) {
  const SweepSpec s = LoadSweepSpec(Spec("heat", R"(
scenes: [block]
seeds: [1, 2]
axes:
  sim.lidar.range_noise_m: {values: [0.01, 0.03]}
  sim.lidar.dropout_probability: {values: [0.001, 0.1]}
metrics: [ape_se3_mean_m]
)"));
  const std::vector<SweepRun> runs = ExpandRuns(s);
  std::map<std::string, RunResult> results;
  for (const SweepRun& r : runs) {
    RunResult res;
    res.id = r.id;
    res.metrics["ape_se3_mean_m"] = r.values[0] + r.values[1] + 0.001 * r.seed;
    results[r.id] = res;
  }
  const std::string out = Scratch("heat_out");
  WriteSweepReport(out, s, runs, results);
  EXPECT_TRUE(fs::exists(out + "/figures/heat-ape_se3_mean_m-block.png"));
  EXPECT_TRUE(fs::exists(out + "/figures/ape_se3_mean_m-vs-sim.lidar.range_noise_m.png"));
  const std::string md = ReadFile(out + "/report.md");
  EXPECT_NE(md.find("heat-ape_se3_mean_m-block.png"), std::string::npos) << md;
  fs::remove_all(out);
}

}  // namespace
}  // namespace galio

namespace galio {
namespace {

// The same sweep through a real Slurm job array (a single-node cluster the test starts) gives
// the local executor's runs.csv.
TEST(SlurmSweep, TheJobArrayGivesTheLocalRunsCsv) {
  test::SlurmCluster cluster;
  ASSERT_TRUE(cluster.error().empty()) << cluster.error();
  const std::string spec = Spec("slurm", R"(
description: the Slurm test sweep
scenes: [industrial, block]
seeds: [1, 2]
duration_s: 6
run: estimate_no_gps
axes:
  sim.lidar.range_noise_m: {values: [0.01, 0.05]}
metrics: [ape_se3_mean_m, ape_se3_max_m, diverged, gps_used]
)");
  const std::string local = Scratch("slurm_local"), slurm = Scratch("slurm_array");
  const test_cli::Result a = test_cli::Galio("sweep " + spec + " --out " + local + " --jobs 2");
  ASSERT_EQ(a.status, 0) << a.output;
  const test_cli::Result b =
      test_cli::Galio("sweep " + spec + " --out " + slurm + " --executor slurm --jobs 2");
  ASSERT_EQ(b.status, 0) << b.output;
  EXPECT_EQ(Measured(slurm + "/runs.csv"), Measured(local + "/runs.csv"));
  EXPECT_TRUE(fs::exists(slurm + "/slurm/task.sh"));
  for (const std::string& p : {spec, local, slurm}) fs::remove_all(p);
}

}  // namespace
}  // namespace galio
