// The LPMS-ME1 serial source against a pseudo terminal: a fake device on the master side
// answers commands as the LP-BUS protocol says and streams data packets. Configure() sends the
// documented command sequence and checks the device's register; samples stream through Poll();
// a refused command, a silent device, a wrong baud rate (bytes without frames) and a device
// that goes away are errors that say so, and none of them hangs.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "drivers/lpms/lpbus_bytes.h"
#include "drivers/lpms/lpbus_framer.h"
#include "drivers/lpms/lpms_commands.h"
#include "drivers/lpms/lpms_serial_source.h"

namespace galio {
namespace {

class PseudoTerminal {
 public:
  PseudoTerminal() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
      throw std::runtime_error("no pseudo terminal");
    }
    slave_ = ::ptsname(master_);
  }
  ~PseudoTerminal() { Close(); }
  void Write(const std::vector<uint8_t>& bytes) {
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(master_, bytes.data() + done, bytes.size() - done);
      if (n <= 0) return;
      done += static_cast<size_t>(n);
    }
  }
  // Bytes the source wrote, waiting at most timeout_ms for the first.
  std::vector<uint8_t> Read(int timeout_ms) {
    struct pollfd p = {master_, POLLIN, 0};
    std::vector<uint8_t> out;
    if (::poll(&p, 1, timeout_ms) <= 0 || !(p.revents & POLLIN)) return out;
    uint8_t buffer[512];
    const ssize_t n = ::read(master_, buffer, sizeof(buffer));
    if (n > 0) out.assign(buffer, buffer + n);
    return out;
  }
  void Close() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
  }
  const std::string& slave() const { return slave_; }

 private:
  int master_ = -1;
  std::string slave_;
};

// The device's data at counter k: gyro and accel that change every sample.
LpmsPacket DevicePacket(uint32_t k) {
  LpmsPacket p;
  p.timestamp = k;
  p.gyro = {0.01 * std::sin(0.1 * k), -0.5 + 1e-3 * k, 2.0};
  p.accel = {0.02, -0.01 * std::cos(0.05 * k), -1.0};
  p.quaternion = {1, 0, 0, 0};
  return p;
}

// Answers like an LPMS-ME1 on the master side of `pty`: ACK to mode changes and settings
// (NACK to `refuse`), the register to GET_CONFIG, and `stream_count` packets in the set format
// after GOTO_STREAM_MODE.
class FakeDevice {
 public:
  FakeDevice(PseudoTerminal* pty, uint16_t refuse, int stream_count)
      : pty_(pty), refuse_(refuse), stream_count_(stream_count), thread_([this] { Run(); }) {}
  ~FakeDevice() {
    stop_ = true;
    thread_.join();
  }
  std::vector<LpbusFrame> received() {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

 private:
  void Run() {
    LpbusFramer framer;
    while (!stop_) {
      const std::vector<uint8_t> bytes = pty_->Read(20);
      std::vector<LpbusFrame> frames;
      framer.Feed(bytes.data(), bytes.size(), &frames);
      for (const LpbusFrame& f : frames) Answer(f);
    }
  }
  void Answer(const LpbusFrame& f) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      received_.push_back(f);
    }
    const uint32_t arg = f.data.size() == 4 ? lpbus_bytes::U32(f.data.data()) : 0;
    if (f.command == refuse_) {
      pty_->Write(LpmsNackFrame());
      return;
    }
    switch (f.command) {
      case kLpbusSetStreamFreq:
        hz_ = static_cast<int>(arg);
        break;
      case kLpbusSetTransmitData:
        format_.fields = arg;
        break;
      case kLpbusSetDataMode:
        format_.int16 = arg == 1;
        break;
      case kLpbusGetConfig:
        pty_->Write(LpmsConfigReplyFrame(EncodeLpmsConfigRegister(format_, hz_)));
        return;
      default:
        break;
    }
    pty_->Write(LpmsAckFrame());
    if (f.command == kLpbusGotoStreamMode) {
      for (int k = 0; k < stream_count_; ++k) {
        LpbusFrame d;
        d.command = kLpbusGetSensorData;
        d.data = EncodeLpmsPacket(DevicePacket(static_cast<uint32_t>(k)), format_);
        pty_->Write(EncodeLpbusFrame(d));
      }
    }
  }

  PseudoTerminal* pty_;
  uint16_t refuse_;
  int stream_count_;
  int hz_ = 100;
  LpmsOutputFormat format_;
  std::mutex mutex_;
  std::vector<LpbusFrame> received_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

SerialConfig FastPort() {
  SerialConfig c;
  c.baud = 115200;
  c.read_timeout_s = 0.05;
  return c;
}

TEST(LpmsSerial, MissingDeviceIsAnErrorNamingIt) {
  const std::string missing = "/dev/galio-no-such-imu";
  try {
    LpmsSerialSource source(missing, FastPort());
    FAIL() << "opened a missing device";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

TEST(LpmsSerial, ConfigureSendsTheCommandSequenceThenSamplesStream) {
  PseudoTerminal pty;
  LpmsSerialSource source(pty.slave(), FastPort());
  FakeDevice device(&pty, 0xFFFF, 300);
  LpmsStreamSettings settings;
  settings.stream_hz = 400;
  settings.format.fields = kLpmsGyro | kLpmsAccel | kLpmsQuaternion;
  settings.format.int16 = true;
  const LpmsConfigRegister reg = source.Configure(settings);
  EXPECT_TRUE(reg.format == settings.format);
  EXPECT_EQ(reg.stream_hz, 400);

  std::vector<ImuSample> samples;
  // Until the 300 arrive, or 20 s: the fake device's thread may be starved on a loaded
  // machine (206 of 300 in 200 polls while two estimates ran on both cores).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (samples.size() < 300 && std::chrono::steady_clock::now() < deadline) {
    for (const ImuSample& s : source.Poll()) samples.push_back(s);
  }
  ASSERT_EQ(samples.size(), 300u) << source.Diagnosis();
  for (uint32_t k = 0; k < samples.size(); ++k) {
    const LpmsPacket p = DevicePacket(k);
    EXPECT_DOUBLE_EQ(samples[k].t, k * kLpmsTickS);
    EXPECT_NEAR(samples[k].gyro.x(), p.gyro[0], 0.5e-3);  // int16 step 1e-3 rad/s
    EXPECT_NEAR(samples[k].gyro.y(), p.gyro[1], 0.5e-3);
    EXPECT_NEAR(samples[k].accel.z(), 9.80665, 0.5e-3 * 9.80665);
  }
  // What the device received: the documented frames, in order.
  const std::vector<LpbusFrame> got = device.received();
  const std::vector<std::vector<uint8_t>> expected = {
      LpmsGotoCommandMode(),
      LpmsSetStreamFrequency(400),
      LpmsSetTransmitData(kLpmsGyro | kLpmsAccel | kLpmsQuaternion),
      LpmsSetDataMode(true),
      LpmsGetConfig(),
      LpmsGotoStreamMode()};
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(EncodeLpbusFrame(got[i]), expected[i]) << i;
  EXPECT_EQ(source.counters().acks, 5u);
}

TEST(LpmsSerial, RefusedCommandIsAnErrorNamingIt) {
  PseudoTerminal pty;
  LpmsSerialSource source(pty.slave(), FastPort());
  FakeDevice device(&pty, kLpbusSetStreamFreq, 0);
  try {
    source.Configure(LpmsStreamSettings());
    FAIL() << "NACK ignored";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("refused SET_STREAM_FREQ"), std::string::npos) << e.what();
  }
  EXPECT_THROW(source.Configure(LpmsStreamSettings{333, {}}), std::invalid_argument);
}

TEST(LpmsSerial, SilentDeviceTimesOutSayingSo) {
  PseudoTerminal pty;
  LpmsSerialSource source(pty.slave(), FastPort());
  EXPECT_TRUE(source.Poll().empty());  // back after the read timeout
  try {
    source.Command(LpmsGotoCommandMode(), 0.2);
    FAIL() << "no error from a silent device";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no answer to GOTO_COMMAND_MODE"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("no bytes"), std::string::npos) << e.what();
  }
}

TEST(LpmsSerial, WrongBaudRateShowsAsBytesWithoutFrames) {
  PseudoTerminal pty;
  LpmsSerialSource source(pty.slave(), FastPort());
  // At the wrong rate a UART delivers bytes, but never a frame.
  std::mt19937 rng(2);
  std::vector<uint8_t> noise(2000);
  for (uint8_t& b : noise) b = static_cast<uint8_t>(rng());
  pty.Write(noise);
  try {
    source.Command(LpmsGotoCommandMode(), 0.2);
    FAIL() << "no error from noise";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("wrong baud rate"), std::string::npos) << e.what();
  }
  EXPECT_GT(source.counters().framer.garbage_bytes, 0u);
  EXPECT_EQ(source.counters().framer.frames, 0u);
}

TEST(LpmsSerial, StreamInPiecesThenTheDeviceGoesAway) {
  PseudoTerminal pty;
  LpmsSerialSource source(pty.slave(), FastPort());
  std::vector<uint8_t> stream;
  for (uint32_t k = 0; k < 500; ++k) {
    LpbusFrame d;
    d.command = kLpbusGetSensorData;
    d.data = EncodeLpmsPacket(DevicePacket(k), LpmsOutputFormat());
    const std::vector<uint8_t> f = EncodeLpbusFrame(d);
    stream.insert(stream.end(), f.begin(), f.end());
  }
  std::vector<ImuSample> samples;
  for (size_t at = 0; at < stream.size(); at += 333) {
    const size_t end = std::min(stream.size(), at + 333);
    pty.Write(std::vector<uint8_t>(stream.begin() + at, stream.begin() + end));
    for (int i = 0; i < 100 && source.bytes_read() < end; ++i) {
      for (const ImuSample& s : source.Poll()) samples.push_back(s);
    }
  }
  ASSERT_EQ(samples.size(), 500u);
  EXPECT_NEAR(samples[499].gyro.y(), DevicePacket(499).gyro[1], 1e-7);

  pty.Close();
  try {
    for (int i = 0; i < 3; ++i) source.Poll();
    ADD_FAILURE() << "no error after the device closed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(pty.slave()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace galio
