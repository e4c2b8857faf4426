// `galio simulate --device-streams`: imu.lpbus holds the same IMU samples as imu.csv, as an
// LPMS-ME1 would stream them (decoded through drivers/lpms with the clock offset meta.yaml
// gives); without the flag there is no such file; an IMU rate the device cannot stream at is
// an input error before anything is simulated.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "drivers/dataset/dataset_reader.h"
#include "drivers/lpms/lpms_log_reader.h"
#include "tests/cli_runner.h"

namespace galio {
namespace {
namespace fs = std::filesystem;

class LpmsSimulateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("galio_lpms_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

const char* kShort = "simulate --scene block --duration 3 --no-render --threads 1";

TEST_F(LpmsSimulateCli, ImuStreamDecodesToTheCsvSamples) {
  const fs::path out = dir_ / "ds";
  const test_cli::Result r =
      test_cli::Galio(std::string(kShort) + " --device-streams --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const YAML::Node meta = YAML::LoadFile((out / "meta.yaml").string());
  ASSERT_TRUE(meta["device_streams"]["imu"]) << "meta.yaml does not describe imu.lpbus";
  EXPECT_EQ(meta["device_streams"]["imu"]["file"].as<std::string>(), "imu.lpbus");
  EXPECT_EQ(meta["device_streams"]["imu"]["rate_hz"].as<int>(), 400);

  LpmsDecoderConfig config;
  config.clock_offset_s = meta["device_streams"]["imu"]["clock_offset_s"].as<double>();
  const LpmsLog log = ReadLpmsLog((out / "imu.lpbus").string(), config);
  const DatasetReader dataset(out.string());
  const std::vector<ImuSample>& csv = dataset.imu();
  ASSERT_GT(csv.size(), 1000u);
  ASSERT_EQ(log.samples.size(), csv.size()) << log.counters.Summary();
  EXPECT_EQ(log.counters.framer.garbage_bytes, 0u);
  EXPECT_EQ(log.stream_hz, 400);
  for (size_t i = 0; i < csv.size(); ++i) {
    // The CSV keeps 6 decimals of time, 9 of rate and 8 of force; LP-BUS float32 24 bits.
    ASSERT_NEAR(log.samples[i].t, csv[i].t, 1e-6) << i;
    for (int a = 0; a < 3; ++a) {
      ASSERT_NEAR(log.samples[i].gyro[a], csv[i].gyro[a], 1.2e-7 * std::fabs(csv[i].gyro[a]) + 1e-9)
          << i;
      ASSERT_NEAR(log.samples[i].accel[a], csv[i].accel[a],
                  1.2e-7 * std::fabs(csv[i].accel[a]) + 1e-8)
          << i;
    }
  }
}

TEST_F(LpmsSimulateCli, NoFlagNoStreamAndBadRateIsAnInputError) {
  const fs::path plain = dir_ / "plain";
  ASSERT_EQ(test_cli::Galio(std::string(kShort) + " --out " + plain.string()).status, 0);
  EXPECT_FALSE(fs::exists(plain / "imu.lpbus"));

  const fs::path bad = dir_ / "bad";
  const test_cli::Result r = test_cli::Galio(
      std::string(kShort) + " --device-streams --set imu.rate_hz=333 --out " + bad.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("imu.rate_hz"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(bad));
}

}  // namespace
}  // namespace galio
