// A bad revolution is skipped, not fatal: a short block drive with one PCD missing, one
// truncated, one zero-byte, one garbage and one with a point on ring 16 completes, names each
// file, writes the events, and its trajectory stays near the clean run's. And index.csv rows
// out of order are an error (exit 2) naming the line, an exact repeat is dropped.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "drivers/files/tum_io.h"
#include "tests/cli_runner.h"
#include "tests/suite_setup.h"

namespace galio {
namespace {
namespace fs = std::filesystem;
using test_cli::Galio;
using test_cli::Result;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// One 4 s block drive and its clean estimate, shared by the tests.
class BadRevolutionCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ =
        new fs::path(fs::temp_directory_path() / ("galio_badrev_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
    setup_.Reset();
    const Result sim = Galio("simulate --scene block --duration 4 --no-render --threads 1 --out " +
                             (*root_ / "clean").string());
    if (!setup_.Require(sim.status == 0, "simulate: " + sim.output)) return;
    const Result est = Galio("estimate " + (*root_ / "clean").string() + " --no-gps --out " +
                             (*root_ / "clean_run").string());
    setup_.Require(est.status == 0, "estimate: " + est.output);
  }
  void SetUp() override { setup_.Check(); }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  // A copy of the clean dataset to break.
  fs::path Copy(const std::string& name) const {
    const fs::path to = *root_ / name;
    fs::copy(*root_ / "clean", to, fs::copy_options::recursive);
    return to;
  }
  static fs::path* root_;
  static inline test::SuiteSetup setup_;
};
fs::path* BadRevolutionCli::root_ = nullptr;

std::string Pcd(int i) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d.pcd", i);
  return name;
}

// Sets the ring of point `k` of a PCD galio wrote (22-byte records after "DATA binary\n").
void SetRing(const fs::path& path, size_t k, uint16_t ring) {
  std::string bytes = ReadText(path);
  const size_t data = bytes.find("DATA binary\n") + 12;
  std::memcpy(&bytes[data + 22 * k + 16], &ring, 2);
  WriteText(path, bytes);
}

// The largest distance between the positions of `a` and `b` at the times both have.
double MaxGap(const Trajectory& a, const Trajectory& b, size_t* common) {
  double worst = 0;
  *common = 0;
  size_t j = 0;
  for (const StampedPose& p : a) {
    while (j < b.size() && b[j].t < p.t - 1e-6) ++j;
    if (j == b.size() || std::abs(b[j].t - p.t) > 1e-6) continue;
    ++*common;
    worst =
        std::max(worst, (p.T_world_body.translation() - b[j].T_world_body.translation()).norm());
  }
  return worst;
}

TEST_F(BadRevolutionCli, BadFilesAreSkippedReportedAndCostLittle) {
  const fs::path data = Copy("bad");
  const fs::path lidar = data / "lidar";
  // Five faults a fifth of a second apart or more, after the estimator has initialised.
  fs::remove(lidar / Pcd(12));
  fs::resize_file(lidar / Pcd(17), fs::file_size(lidar / Pcd(17)) / 2);
  fs::resize_file(lidar / Pcd(22), 0);
  WriteText(lidar / Pcd(27), std::string("\x7f\x45\x4c\x46 not a point cloud \xff\xfe\n", 27));
  SetRing(lidar / Pcd(32), 100, 16);
  const fs::path run = *root_ / "bad_run";
  const Result r = Galio("estimate " + data.string() + " --no-gps --out " + run.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const std::string& text :
       {Pcd(12) + "': cannot open: No such file",
        Pcd(17) + "': truncated: ", Pcd(22) + "': zero-byte file", Pcd(27) + "': not a PCD file",
        Pcd(32) + ": 1 point with ring >= 16"}) {
    EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
  }
  EXPECT_NE(r.output.find("input: 4 revolutions skipped, 5 faults in all"), std::string::npos)
      << r.output;
  const std::string events = ReadText(run / "events.csv");
  size_t skipped = 0;
  for (size_t at = 0;
       (at = events.find(",bad_revolution,0.1000,skipped,", at)) != std::string::npos; ++at) {
    ++skipped;
  }
  EXPECT_EQ(skipped, 4u) << events;
  EXPECT_NE(events.find(",bad_points,0.1000,dropped,\"lidar/" + Pcd(32)), std::string::npos)
      << events;

  // The bound: a skipped revolution's pose is missing, and the next one is predicted by the IMU
  // over 0.2 s instead of 0.1 s, then registered against the same map. The prediction's extra
  // error is about 0.5 * b * dt^2 = 0.5 * 0.05 m/s^2 * (0.2 s)^2 = 1 mm with the accelerometer
  // bias not yet estimated, and the registration pulls the pose back to the map, so the runs
  // agree to the registration's repeatability: millimetres on block (2.3 mm measured, as with
  // the same revolution removed from index.csv). 2 cm is a sixth of one revolution's motion
  // here (13 cm), which a revolution used with garbage points or a wrong time would exceed.
  const Trajectory clean = ReadTum((*root_ / "clean_run" / "trajectory.tum").string());
  const Trajectory bad = ReadTum((run / "trajectory.tum").string());
  EXPECT_EQ(bad.size() + 4, clean.size());
  size_t common = 0;
  const double gap = MaxGap(bad, clean, &common);
  EXPECT_EQ(common, bad.size());
  EXPECT_LT(gap, 0.02) << "positions differ by up to " << gap << " m";

  // `galio run` on the same data says so in its stage line.
  const Result run_r =
      Galio("run --dataset " + data.string() + " --out " + (*root_ / "bad_full_run").string());
  ASSERT_EQ(run_r.status, 0) << run_r.output;
  EXPECT_NE(run_r.output.find("4 bad revolutions skipped (ours/events.csv)"), std::string::npos)
      << run_r.output;
}

TEST_F(BadRevolutionCli, NothingUsableLeftIsAnError) {
  const fs::path data = Copy("none");
  for (const auto& entry : fs::directory_iterator(data / "lidar")) {
    if (entry.path().extension() == ".pcd") fs::resize_file(entry.path(), 0);
  }
  const fs::path run = *root_ / "none_run";
  const Result r = Galio("estimate " + data.string() + " --no-gps --out " + run.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no usable revolution"), std::string::npos) << r.output;
  // The first ten get a line each, the rest a count.
  EXPECT_NE(r.output.find("more faults in the input"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(run));
}

TEST_F(BadRevolutionCli, SwappedIndexRowsAreAnErrorARepeatedRowIsDropped) {
  const fs::path data = Copy("swapped");
  std::vector<std::string> lines;
  std::istringstream in(ReadText(data / "lidar" / "index.csv"));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_GT(lines.size(), 20u);
  std::swap(lines[10], lines[11]);
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  WriteText(data / "lidar" / "index.csv", text);
  const fs::path run = *root_ / "swapped_run";
  Result r = Galio("estimate " + data.string() + " --no-gps --out " + run.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("index.csv:12: field 't_start'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rows out of time order"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(run));

  std::swap(lines[10], lines[11]);
  lines.insert(lines.begin() + 11, lines[10]);
  text.clear();
  for (const std::string& line : lines) text += line + "\n";
  WriteText(data / "lidar" / "index.csv", text);
  r = Galio("estimate " + data.string() + " --no-gps --out " + run.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("index.csv:12: repeats line 11"), std::string::npos) << r.output;
  EXPECT_NE(ReadText(run / "events.csv").find("index_row_dropped"), std::string::npos);
  // The same revolutions, so the same trajectory.
  EXPECT_EQ(ReadText(run / "trajectory.tum"), ReadText(*root_ / "clean_run" / "trajectory.tum"));
}

// The lines of a file, and a file of lines.
std::vector<std::string> Lines(const fs::path& path) {
  std::vector<std::string> lines;
  std::istringstream in(ReadText(path));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void WriteLines(const fs::path& path, const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  WriteText(path, text);
}

TEST_F(BadRevolutionCli, ImuRowsRepeatedAreDroppedReversedAreAnError) {
  const fs::path data = Copy("imu");
  std::vector<std::string> lines = Lines(data / "imu.csv");
  ASSERT_GT(lines.size(), 1000u);
  const std::vector<std::string> clean = lines;
  lines.insert(lines.begin() + 501, lines[500]);  // a logger writing a row twice
  WriteLines(data / "imu.csv", lines);
  const fs::path run = *root_ / "imu_run";
  Result r = Galio("estimate " + data.string() + " --no-gps --out " + run.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("imu.csv:502: repeats line 501"), std::string::npos) << r.output;
  EXPECT_NE(ReadText(run / "events.csv").find("imu_row_dropped"), std::string::npos);
  EXPECT_EQ(ReadText(run / "trajectory.tum"), ReadText(*root_ / "clean_run" / "trajectory.tum"));

  lines = clean;
  std::swap(lines[700], lines[701]);
  WriteLines(data / "imu.csv", lines);
  r = Galio("estimate " + data.string() + " --no-gps --out " + run.string() + " --overwrite");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("imu.csv:702: field 't'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rows out of time order"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(run / "trajectory.tum"));  // the earlier run is left as it was
}

}  // namespace
}  // namespace galio
