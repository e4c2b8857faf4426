// LPMS-ME1 data packets built byte by byte, in float32 and int16 modes and with several sets
// of output fields, decode to the values put in; the configuration register round-trips; the
// units come out as galio's ImuSample wants them (rad/s, specific force in m/s^2).
#include "drivers/lpms/lpms_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "drivers/lpms/lpms_units.h"

namespace galio {
namespace {

using Bytes = std::vector<uint8_t>;

void PutU32(uint32_t v, Bytes* b) {
  for (int i = 0; i < 4; ++i) b->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void PutFloat(float f, Bytes* b) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  PutU32(u, b);
}
void PutShort(int v, Bytes* b) {
  const uint16_t u = static_cast<uint16_t>(static_cast<int16_t>(v));
  b->push_back(static_cast<uint8_t>(u));
  b->push_back(static_cast<uint8_t>(u >> 8));
}

TEST(LpmsData, Float32GyroAccelDecodes) {
  Bytes b;
  PutU32(123456, &b);
  for (float v : {0.5f, -1.25f, 3.0f}) PutFloat(v, &b);     // gyro [rad/s]
  for (float v : {0.01f, -0.02f, -0.98f}) PutFloat(v, &b);  // accel [g]
  LpmsOutputFormat format;
  format.fields = kLpmsGyro | kLpmsAccel;
  ASSERT_EQ(format.PacketSize(), b.size());
  LpmsPacket p;
  ASSERT_TRUE(DecodeLpmsPacket(b.data(), b.size(), format, &p));
  EXPECT_EQ(p.timestamp, 123456u);
  EXPECT_EQ(p.gyro[0], 0.5f);
  EXPECT_EQ(p.gyro[1], -1.25f);
  EXPECT_EQ(p.gyro[2], 3.0f);
  EXPECT_EQ(p.accel[0], 0.01f);
  EXPECT_EQ(p.accel[1], -0.02f);
  EXPECT_EQ(p.accel[2], -0.98f);

  // To galio units: the device reads minus the specific force, in g.
  const ImuSample s = ImuSampleFromLpms(p, 308.64, LpmsUnits());
  EXPECT_EQ(s.t, 308.64);
  EXPECT_DOUBLE_EQ(s.gyro.x(), 0.5);
  EXPECT_NEAR(s.accel.z(), 0.98f * 9.80665, 1e-12);  // lying flat: +1 g up in galio
  EXPECT_NEAR(s.accel.x(), -0.01f * 9.80665, 1e-12);
  LpmsUnits plain;
  plain.accel_is_minus_specific_force = false;
  EXPECT_NEAR(ImuSampleFromLpms(p, 0, plain).accel.z(), -0.98f * 9.80665, 1e-12);
}

TEST(LpmsData, Float32EveryFieldInPayloadOrder) {
  LpmsOutputFormat format;
  format.fields = kLpmsAllFields;
  Bytes b;
  PutU32(7, &b);
  // Payload order: gyro, accel, mag, angular velocity, quaternion, Euler, linear accel,
  // pressure, altitude, temperature, heave. Value = 10 x field + component.
  const int counts[] = {3, 3, 3, 3, 4, 3, 3, 1, 1, 1, 1};
  for (int f = 0; f < 11; ++f) {
    for (int i = 0; i < counts[f]; ++i) PutFloat(10.0f * (f + 1) + i, &b);
  }
  ASSERT_EQ(format.PacketSize(), b.size());
  EXPECT_EQ(b.size(), 108u);  // the largest packet
  LpmsPacket p;
  ASSERT_TRUE(DecodeLpmsPacket(b.data(), b.size(), format, &p));
  EXPECT_EQ(p.gyro[2], 12);
  EXPECT_EQ(p.accel[0], 20);
  EXPECT_EQ(p.magnetometer[1], 31);
  EXPECT_EQ(p.angular_velocity[2], 42);
  EXPECT_EQ(p.quaternion[3], 53);
  EXPECT_EQ(p.euler[0], 60);
  EXPECT_EQ(p.linear_accel[2], 72);
  EXPECT_EQ(p.pressure, 80);
  EXPECT_EQ(p.altitude, 90);
  EXPECT_EQ(p.temperature, 100);
  EXPECT_EQ(p.heave, 110);
}

TEST(LpmsData, Int16ModeScalesEachField) {
  LpmsOutputFormat format;
  format.int16 = true;
  format.fields = kLpmsGyro | kLpmsAccel | kLpmsMagnetometer | kLpmsQuaternion | kLpmsEuler;
  Bytes b;
  PutU32(4000000000u, &b);                                // above 2^31: unsigned
  for (int v : {1234, -32768, 32767}) PutShort(v, &b);    // gyro x1000
  for (int v : {-1000, 15, 0}) PutShort(v, &b);           // accel x1000
  for (int v : {2550, -4012, 1}) PutShort(v, &b);         // mag x100
  for (int v : {10000, 0, -7071, 7071}) PutShort(v, &b);  // quaternion x10000
  for (int v : {31415, -15708, 1}) PutShort(v, &b);       // Euler x10000
  ASSERT_EQ(format.PacketSize(), b.size());
  LpmsPacket p;
  ASSERT_TRUE(DecodeLpmsPacket(b.data(), b.size(), format, &p));
  EXPECT_EQ(p.timestamp, 4000000000u);
  EXPECT_DOUBLE_EQ(p.gyro[0], 1.234);
  EXPECT_DOUBLE_EQ(p.gyro[1], -32.768);
  EXPECT_DOUBLE_EQ(p.gyro[2], 32.767);
  EXPECT_DOUBLE_EQ(p.accel[0], -1.0);
  EXPECT_DOUBLE_EQ(p.accel[1], 0.015);
  EXPECT_DOUBLE_EQ(p.magnetometer[0], 25.5);
  EXPECT_DOUBLE_EQ(p.magnetometer[1], -40.12);
  EXPECT_DOUBLE_EQ(p.quaternion[0], 1.0);
  EXPECT_DOUBLE_EQ(p.quaternion[2], -0.7071);
  EXPECT_DOUBLE_EQ(p.euler[0], 3.1415);
  EXPECT_DOUBLE_EQ(p.euler[1], -1.5708);
  // Fields not in the format stay zero.
  EXPECT_EQ(p.linear_accel[0], 0);
  EXPECT_EQ(p.angular_velocity[0], 0);
}

TEST(LpmsData, Int16FieldSetsWithoutGyroOrderTheRest) {
  // Without the gyro, the accel comes right after the timestamp; linear accel and
  // temperature after the Euler angles.
  LpmsOutputFormat format;
  format.int16 = true;
  format.fields = kLpmsAccel | kLpmsLinearAccel | kLpmsTemperature;
  Bytes b;
  PutU32(1, &b);
  for (int v : {1, 2, 3}) PutShort(v, &b);
  for (int v : {-4, -5, -6}) PutShort(v, &b);
  PutShort(2345, &b);
  LpmsPacket p;
  ASSERT_TRUE(DecodeLpmsPacket(b.data(), b.size(), format, &p));
  EXPECT_DOUBLE_EQ(p.accel[2], 0.003);
  EXPECT_DOUBLE_EQ(p.linear_accel[0], -0.004);
  EXPECT_DOUBLE_EQ(p.temperature, 23.45);
  EXPECT_EQ(p.gyro[0], 0);
}

TEST(LpmsData, WrongSizeIsAnErrorNamingBothSizes) {
  LpmsOutputFormat format;  // float32 gyro + accel: 28 bytes
  const Bytes b(27, 0);
  LpmsPacket p;
  std::string error;
  EXPECT_FALSE(DecodeLpmsPacket(b.data(), b.size(), format, &p, &error));
  EXPECT_NE(error.find("27 bytes"), std::string::npos) << error;
  EXPECT_NE(error.find("28"), std::string::npos) << error;
  EXPECT_NE(error.find("gyro accel"), std::string::npos) << error;
}

TEST(LpmsData, EncoderWritesWhatTheDecoderReadsAndClipsInt16) {
  for (bool int16 : {false, true}) {
    LpmsOutputFormat format;
    format.int16 = int16;
    format.fields = kLpmsGyro | kLpmsAccel | kLpmsEuler | kLpmsPressure;
    LpmsPacket in;
    in.timestamp = 99;
    in.gyro = {0.1234, -2.5, 40.0};  // 40 rad/s is beyond the int16 range (32.767)
    in.accel = {0.001, -0.9996, 1.5};
    in.euler = {-3.0, 0.5, 1.0};
    in.pressure = 101.3;
    const Bytes b = EncodeLpmsPacket(in, format);
    ASSERT_EQ(b.size(), format.PacketSize());
    LpmsPacket out;
    ASSERT_TRUE(DecodeLpmsPacket(b.data(), b.size(), format, &out));
    EXPECT_EQ(out.timestamp, 99u);
    const double step = int16 ? 0.5e-3 : 1e-6;  // half an int16 step; float32 rounding
    EXPECT_NEAR(out.gyro[0], 0.1234, step);
    EXPECT_NEAR(out.accel[1], -0.9996, step);
    EXPECT_NEAR(out.euler[0], -3.0, int16 ? 0.5e-4 : 1e-6);
    EXPECT_NEAR(out.pressure, 101.3, int16 ? 0.005 : 1e-5);
    EXPECT_EQ(out.gyro[2], int16 ? 32.767 : 40.0);
  }
}

TEST(LpmsData, ConfigRegisterRoundTripsAndKnowsTheRates) {
  EXPECT_EQ(LpmsStreamRates(), (std::vector<int>{5, 10, 25, 50, 100, 200, 400}));
  EXPECT_EQ(LpmsRateCode(400), 6);
  EXPECT_EQ(LpmsRateCode(5), 0);
  EXPECT_EQ(LpmsRateCode(300), -1);
  LpmsOutputFormat format;
  format.fields = kLpmsGyro | kLpmsAccel | kLpmsQuaternion;
  format.int16 = true;
  const uint32_t reg = EncodeLpmsConfigRegister(format, 400);
  EXPECT_EQ(reg, (1u << 12) | (1u << 11) | (1u << 18) | (1u << 22) | 6u);
  const LpmsConfigRegister r = DecodeLpmsConfigRegister(reg | (1u << 30));  // + autocalibration
  EXPECT_TRUE(r.format == format);
  EXPECT_EQ(r.stream_hz, 400);
  EXPECT_EQ(DecodeLpmsConfigRegister(7).stream_hz, 0);  // code 7: no such rate
  EXPECT_EQ(format.Describe(), "int16: gyro accel quaternion");
}

}  // namespace
}  // namespace galio
