// `galio simulate --pcap` writes lidar.pcap, the dataset's revolutions as VLP-16 data
// packets: our decoder gives back the PCD files' points (within the packet quantisation),
// PCL's VLPGrabber reads the capture as it reads a real one, and `galio decode velodyne` writes
// the same revolutions as PCD files with an index, or fails cleanly on bad input.
#include <gtest/gtest.h>
#include <pcl/io/vlp_grabber.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/units.h"
#include "drivers/files/pcd_io.h"
#include "drivers/velodyne/vlp16_geometry.h"
#include "drivers/velodyne/vlp16_pcap_decoding.h"
#include "tests/cli_runner.h"
#include "tests/suite_setup.h"
#include "tests/vlp16_pcl_oracle.h"

namespace galio {
namespace {
namespace fs = std::filesystem;

std::vector<std::vector<std::string>> Csv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

class Vlp16SimulatePcap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("galio_vlp16_pcap_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    setup_.Reset();
    const test_cli::Result r = test_cli::Galio(
        "simulate --scene block --seed 4 --duration 2 --no-render --threads 2 --pcap --out " +
        (dir_ / "ds").string());
    setup_.Require(r.status == 0, "simulate: " + r.output);
  }
  void SetUp() override { setup_.Check(); }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  static inline test::SuiteSetup setup_;
};
fs::path Vlp16SimulatePcap::dir_;

// Dataset time 0 is the default start_time_utc, 02:00:00Z: on the hour, so the packets' clock
// (seconds past the hour) reads dataset time.
TEST_F(Vlp16SimulatePcap, OurDecoderGivesBackTheDatasetsRevolutions) {
  const fs::path ds = dir_ / "ds";
  const Vlp16Capture capture = DecodeVlp16Pcap((ds / "lidar.pcap").string(), {});
  const auto index = Csv(ds / "lidar" / "index.csv");
  ASSERT_EQ(capture.revolutions.size() + 1, index.size()) << capture.Summary();
  EXPECT_EQ(capture.counters.lost + capture.counters.late + capture.counters.malformed +
                capture.counters.azimuth_jumps + capture.counters.foreign,
            0u);
  for (size_t k = 0; k < capture.revolutions.size(); ++k) {
    const LidarScan& ours = capture.revolutions[k];
    const LidarScan pcd = ReadPcd((ds / "lidar" / index[k + 1][0]).string());
    EXPECT_NEAR(ours.t_start, std::stod(index[k + 1][1]), 1e-6);
    EXPECT_NEAR(ours.t_end, std::stod(index[k + 1][2]), 1e-6);
    ASSERT_EQ(ours.points.size(), pcd.points.size()) << "revolution " << k;
    for (size_t i = 0; i < pcd.points.size(); ++i) {
      const LidarPoint& a = pcd.points[i];
      const LidarPoint& b = ours.points[i];
      const Eigen::Vector3d pa(a.x, a.y, a.z), pb(b.x, b.y, b.z);
      // 2 mm range units, 0.01 deg block azimuths (0.005 deg after interpolation).
      ASSERT_LT((pa - pb).norm(), 1e-3 + pa.norm() * DegToRad(0.005) + 1e-5) << k << " " << i;
      ASSERT_EQ(a.ring, b.ring);
      ASSERT_NEAR(a.time, b.time, 1e-6);
      ASSERT_EQ(std::lround(a.intensity), b.intensity);
    }
  }
}

TEST_F(Vlp16SimulatePcap, VlpGrabberReadsTheCapture) {
  const fs::path ds = dir_ / "ds";
  const Vlp16Capture capture = DecodeVlp16Pcap((ds / "lidar.pcap").string(), {});
  ASSERT_GE(capture.revolutions.size(), 10u);
  // PCL emits a sweep when its azimuth wraps. That includes the last revolution: the blocks
  // without returns that fill its last packet hold the azimuth at 359.91 deg, and PCL adds half
  // the packet's block step (0.2 deg) to their second sequence.
  const size_t expected = capture.revolutions.size();
  const std::vector<pcl::PointCloud<pcl::PointXYZI>::ConstPtr> sweeps =
      vlp16_oracle::PclSweeps((ds / "lidar.pcap").string(), expected);
  ASSERT_EQ(sweeps.size(), expected);
  const Vlp16Geometry geometry(VelodyneModel::kVlp16);
  double worst_range = 0, worst_azimuth = 0;
  for (size_t k = 0; k < expected; ++k) {
    const LidarScan& ours = capture.revolutions[k];
    const auto& sweep = *sweeps[k];
    ASSERT_EQ(sweep.size(), ours.points.size()) << "revolution " << k;
    for (size_t i = 0; i < sweep.size(); ++i) {
      const LidarPoint& p = ours.points[i];
      const double h = geometry.laser(Vlp16Geometry::LaserOfRing(p.ring)).height_m;
      // PCL's axes to ours: x = y', y = -x'. PCL has no beam offsets and one azimuth per
      // sequence (up to 15 firings = 0.125 deg behind ours at 600 rpm).
      const Eigen::Vector3d pcl(sweep[i].y, -sweep[i].x, sweep[i].z);
      const Eigen::Vector3d beam(p.x, p.y, p.z - h);
      worst_range = std::max(worst_range, std::fabs(pcl.norm() - beam.norm()));
      ASSERT_NEAR(pcl.norm(), beam.norm(), 1e-3) << k << " " << i;
      ASSERT_NEAR(pcl.z(), beam.z(), 1e-3) << k << " " << i;
      double lead = std::atan2(-beam.y(), beam.x()) - std::atan2(-pcl.y(), pcl.x());
      lead = RadToDeg(std::remainder(lead, 2 * M_PI));
      worst_azimuth = std::max(worst_azimuth, std::fabs(lead));
      ASSERT_GT(lead, -0.015) << k << " " << i;
      ASSERT_LT(lead, 0.145) << k << " " << i;  // 0.125 + PCL truncation 0.01 + half step 0.005
      ASSERT_EQ(sweep[i].intensity, p.intensity);
    }
  }
  std::printf("VLPGrabber: %zu sweeps, ranges within %.3f mm, azimuths within %.3f deg\n", expected,
              worst_range * 1e3, worst_azimuth);
}

TEST_F(Vlp16SimulatePcap, DecodeVelodyneWritesOnePcdPerRevolution) {
  const fs::path ds = dir_ / "ds", out = dir_ / "decoded";
  const test_cli::Result r =
      test_cli::Galio("decode velodyne " + (ds / "lidar.pcap").string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("data packets:"), std::string::npos) << r.output;
  const auto index = Csv(out / "index.csv");
  const auto truth = Csv(ds / "lidar" / "index.csv");
  ASSERT_EQ(index.size(), truth.size());
  EXPECT_EQ(index[0], (std::vector<std::string>{"file", "t_start", "t_end"}));
  for (size_t k = 1; k < index.size(); ++k) {
    EXPECT_EQ(index[k][0], truth[k][0]);
    EXPECT_NEAR(std::stod(index[k][1]), std::stod(truth[k][1]), 1e-6);
    const LidarScan a = ReadPcd((out / index[k][0]).string());
    const LidarScan b = ReadPcd((ds / "lidar" / truth[k][0]).string());
    EXPECT_EQ(a.points.size(), b.points.size());
  }
  // An existing folder is kept unless --overwrite; with it, replaced whole.
  const test_cli::Result again =
      test_cli::Galio("decode velodyne " + (ds / "lidar.pcap").string() + " --out " + out.string());
  EXPECT_NE(again.status, 0);
  EXPECT_TRUE(fs::exists(out / "index.csv"));
  EXPECT_EQ(test_cli::Galio("decode velodyne " + (ds / "lidar.pcap").string() + " --out " +
                            out.string() + " --overwrite")
                .status,
            0);
}

TEST_F(Vlp16SimulatePcap, BadInputIsAnInputError) {
  const fs::path out = dir_ / "bad";
  // Not a capture; a capture without VLP-16 data (the data port moved); a bad option value.
  const test_cli::Result text = test_cli::Galio(
      "decode velodyne " + (dir_ / "ds" / "meta.yaml").string() + " --out " + out.string());
  EXPECT_EQ(text.status, 2) << text.output;
  EXPECT_NE(text.output.find("meta.yaml"), std::string::npos) << text.output;
  const test_cli::Result empty =
      test_cli::Galio("decode velodyne " + (dir_ / "ds" / "lidar.pcap").string() +
                      " --data-port 2369 --out " + out.string());
  EXPECT_EQ(empty.status, 2) << empty.output;
  EXPECT_NE(empty.output.find("no VLP-16 revolutions"), std::string::npos) << empty.output;
  const test_cli::Result split =
      test_cli::Galio("decode velodyne " + (dir_ / "ds" / "lidar.pcap").string() +
                      " --split-azimuth 400 --out " + out.string());
  EXPECT_NE(split.status, 0);
  EXPECT_FALSE(fs::exists(out));
}

TEST(Vlp16SimulateNoPcap, WithoutTheFlagThereIsNoCapture) {
  const fs::path out =
      fs::temp_directory_path() / ("galio_vlp16_nopcap_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const test_cli::Result r = test_cli::Galio(
      "simulate --scene block --seed 4 --duration 0.5 --no-render --threads 1 --out " +
      out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(out / "lidar.pcap"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace galio
