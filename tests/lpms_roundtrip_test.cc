// Simulated IMU samples (sensor_models' LPMS-ME1 model) through the LP-BUS encoder and back:
// float32 packets return the samples to float precision, int16 packets to within half a step
// with the error spread of uniform quantisation; times come back on the 2.5 ms counter. Logs
// describe their own format; the decoder follows the counter past its 32-bit wrap and drops
// what it cannot use, counting why.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "drivers/lpms/lpbus_frame.h"
#include "drivers/lpms/lpms_log_reader.h"
#include "drivers/lpms/lpms_stream_encoder.h"
#include "sensor_models/imu_model.h"

namespace galio {
namespace {
namespace fs = std::filesystem;

// Ten seconds at 400 Hz of a vehicle turning and braking, measured by the IMU model.
std::vector<ImuSample> SimulatedSamples() {
  ImuModel model(ImuConfig{}, 42);
  std::vector<ImuSample> out;
  for (int k = 0; k < 4000; ++k) {
    const double t = k / 400.0;
    const Eigen::Vector3d omega(0.2 * std::sin(t), 0.1 * std::cos(3 * t), 1.5 * std::sin(0.7 * t));
    const Eigen::Vector3d f(3.0 * std::sin(0.5 * t), 2.0 * std::cos(t),
                            9.81 + 0.5 * std::sin(5 * t));
    out.push_back(model.Measure(t, omega, f));
  }
  return out;
}

std::vector<ImuSample> RoundTrip(const std::vector<ImuSample>& in, const LpmsEncoderConfig& config,
                                 LpmsDecodeCounters* counters) {
  const LpmsStreamEncoder encoder(config);
  std::vector<uint8_t> bytes = encoder.SessionStart();
  for (const ImuSample& s : in) {
    const std::vector<uint8_t> f = encoder.DataFrame(s);
    bytes.insert(bytes.end(), f.begin(), f.end());
  }
  LpmsDecoderConfig dc;
  dc.clock_offset_s = config.clock_offset_s;
  LpmsStreamDecoder decoder(dc);  // default format: the stream's GET_CONFIG reply sets it
  std::vector<ImuSample> out;
  decoder.Feed(bytes.data(), bytes.size(), &out);
  decoder.Finish(&out);
  *counters = decoder.counters();
  EXPECT_TRUE(decoder.format() == config.format);
  EXPECT_EQ(decoder.stream_hz(), config.stream_hz);
  return out;
}

TEST(LpmsRoundTrip, Float32ReturnsTheSamplesToFloatPrecision) {
  const std::vector<ImuSample> in = SimulatedSamples();
  LpmsEncoderConfig config;
  config.clock_offset_s = -12.5;  // the counter started 12.5 s before the dataset's t = 0
  LpmsDecodeCounters c;
  const std::vector<ImuSample> out = RoundTrip(in, config, &c);
  ASSERT_EQ(out.size(), in.size());
  EXPECT_EQ(c.samples, in.size());
  EXPECT_EQ(c.acks, 2u);
  EXPECT_EQ(c.config_replies, 1u);
  EXPECT_EQ(c.framer.garbage_bytes, 0u);
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_NEAR(out[i].t, in[i].t, 1e-9) << i;
    for (int a = 0; a < 3; ++a) {
      // float32 keeps 24 bits: relative error at most 2^-24 (and one more rounding for g).
      EXPECT_NEAR(out[i].gyro[a], in[i].gyro[a], 1.2e-7 * std::fabs(in[i].gyro[a]) + 1e-15);
      EXPECT_NEAR(out[i].accel[a], in[i].accel[a], 1.2e-7 * std::fabs(in[i].accel[a]) + 1e-15);
    }
  }
}

TEST(LpmsRoundTrip, Int16IsQuantisedToItsStep) {
  const std::vector<ImuSample> in = SimulatedSamples();
  LpmsEncoderConfig config;
  config.format.int16 = true;
  LpmsDecodeCounters c;
  const std::vector<ImuSample> out = RoundTrip(in, config, &c);
  ASSERT_EQ(out.size(), in.size());
  const double gyro_step = 1e-3;             // rad/s
  const double accel_step = 1e-3 * 9.80665;  // m/s^2 (1 mg)
  double gyro_sq = 0, accel_sq = 0;
  for (size_t i = 0; i < in.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const double eg = out[i].gyro[a] - in[i].gyro[a];
      const double ea = out[i].accel[a] - in[i].accel[a];
      ASSERT_LE(std::fabs(eg), 0.5 * gyro_step + 1e-12) << i;
      ASSERT_LE(std::fabs(ea), 0.5 * accel_step + 1e-12) << i;
      gyro_sq += eg * eg;
      accel_sq += ea * ea;
    }
  }
  // Noise spreads the values over many steps, so rounding errors are uniform: RMS step/sqrt(12)
  // (12000 values: the RMS is known to about 1 %; 5 % allowed).
  const double n = 3.0 * in.size();
  EXPECT_NEAR(std::sqrt(gyro_sq / n), gyro_step / std::sqrt(12.0),
              0.05 * gyro_step / std::sqrt(12.0));
  EXPECT_NEAR(std::sqrt(accel_sq / n), accel_step / std::sqrt(12.0),
              0.05 * accel_step / std::sqrt(12.0));
}

TEST(LpmsRoundTrip, EncoderRefusesWhatTheDeviceCannotSend) {
  LpmsEncoderConfig config;
  config.stream_hz = 333;
  EXPECT_THROW(LpmsStreamEncoder{config}, std::invalid_argument);
  config.stream_hz = 400;
  config.format.fields = kLpmsQuaternion;
  EXPECT_THROW(LpmsStreamEncoder{config}, std::invalid_argument);
  config.format.fields = kLpmsGyro | kLpmsAccel;
  const LpmsStreamEncoder encoder(config);
  ImuSample s;
  s.t = 0.001;  // between two counter ticks
  EXPECT_THROW(encoder.DataFrame(s), std::invalid_argument);
  s.t = -1.0;  // before counter zero
  EXPECT_THROW(encoder.DataFrame(s), std::invalid_argument);
}

class LpmsLogFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("galio_lpms_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void WriteBytes(const std::string& name, const std::vector<uint8_t>& b) const {
    std::ofstream(Path(name), std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
  fs::path dir_;
};

TEST_F(LpmsLogFile, LogDescribesItsOwnFormat) {
  const std::vector<ImuSample> in = SimulatedSamples();
  LpmsEncoderConfig config;
  config.format.fields = kLpmsGyro | kLpmsAccel | kLpmsQuaternion | kLpmsTemperature;
  config.format.int16 = true;
  config.stream_hz = 400;
  WriteLpmsLog(Path("imu.lpbus"), in, config);
  // The reader's configured format is wrong on purpose: the log's GET_CONFIG reply wins.
  LpmsDecoderConfig dc;
  dc.format.fields = kLpmsGyro;
  const LpmsLog log = ReadLpmsLog(Path("imu.lpbus"), dc);
  ASSERT_EQ(log.samples.size(), in.size());
  EXPECT_TRUE(log.format == config.format);
  EXPECT_EQ(log.stream_hz, 400);
  EXPECT_EQ(log.counters.wrong_size, 0u);
  EXPECT_NEAR(log.samples.back().gyro.z(), in.back().gyro.z(), 0.5e-3);
}

TEST_F(LpmsLogFile, BadLogsAreClearErrors) {
  EXPECT_THROW(ReadLpmsLog(Path("missing.lpbus")), std::runtime_error);

  WriteBytes("empty.lpbus", {});
  EXPECT_TRUE(ReadLpmsLog(Path("empty.lpbus")).samples.empty());

  std::mt19937 rng(1);
  std::vector<uint8_t> noise(5000);
  for (uint8_t& b : noise) b = static_cast<uint8_t>(rng());
  WriteBytes("noise.lpbus", noise);
  try {
    ReadLpmsLog(Path("noise.lpbus"));
    FAIL() << "noise accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("noise.lpbus"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("without one LP-BUS frame"), std::string::npos);
  }

  // Data packets of 16 bytes and no GET_CONFIG reply: the default format (28 bytes) fits none.
  LpbusFrame f;
  f.command = kLpbusGetSensorData;
  f.data.assign(16, 0);
  std::vector<uint8_t> bytes;
  for (int i = 0; i < 3; ++i) {
    const std::vector<uint8_t> one = EncodeLpbusFrame(f);
    bytes.insert(bytes.end(), one.begin(), one.end());
  }
  WriteBytes("unknown_format.lpbus", bytes);
  try {
    ReadLpmsLog(Path("unknown_format.lpbus"));
    FAIL() << "unknown format accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("16 bytes"), std::string::npos) << e.what();
  }
}

std::vector<uint8_t> DataFrame(uint32_t ticks, double gyro_x, uint16_t id = 1) {
  LpmsPacket p;
  p.timestamp = ticks;
  p.gyro[0] = gyro_x;
  p.accel[2] = -1.0;
  LpbusFrame f;
  f.sensor_id = id;
  f.command = kLpbusGetSensorData;
  f.data = EncodeLpmsPacket(p, LpmsOutputFormat());
  return EncodeLpbusFrame(f);
}

TEST(LpmsStreamDecoder, CounterWrapsAndUnusablePacketsAreCounted) {
  std::vector<uint8_t> bytes;
  const auto add = [&](const std::vector<uint8_t>& b) {
    bytes.insert(bytes.end(), b.begin(), b.end());
  };
  add(DataFrame(0xFFFFFFFEu, 0.1));
  add(DataFrame(0xFFFFFFFFu, 0.2));
  add(DataFrame(0x00000000u, 0.3));           // wrapped: one tick later
  add(DataFrame(0x00000000u, 0.4));           // the same time again: dropped
  add(DataFrame(0x00000001u, std::nan("")));  // not finite: dropped
  add(DataFrame(0x00000002u, 0.6, 7));        // another sensor: skipped
  add(DataFrame(0x00000003u, 0.7));
  LpmsDecoderConfig config;
  config.sensor_id = 1;
  LpmsStreamDecoder decoder(config);
  std::vector<ImuSample> out;
  decoder.Feed(bytes.data(), bytes.size(), &out);
  ASSERT_EQ(out.size(), 4u);
  const double t0 = 4294967294.0 * kLpmsTickS;
  EXPECT_DOUBLE_EQ(out[0].t, t0);
  EXPECT_DOUBLE_EQ(out[2].t, t0 + 2 * kLpmsTickS);
  EXPECT_DOUBLE_EQ(out[3].t, t0 + 5 * kLpmsTickS);
  EXPECT_NEAR(out[3].gyro.x(), 0.7, 1e-7);
  EXPECT_NEAR(out[0].accel.z(), 9.80665, 1e-12);
  const LpmsDecodeCounters c = decoder.counters();
  EXPECT_EQ(c.time_not_increasing, 1u);
  EXPECT_EQ(c.non_finite, 1u);
  EXPECT_EQ(c.other_sensor, 1u);
  EXPECT_EQ(c.samples, 4u);
  EXPECT_NE(c.Summary().find("4 IMU samples"), std::string::npos) << c.Summary();
}

}  // namespace
}  // namespace galio
