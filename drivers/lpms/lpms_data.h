// The LPMS-ME1's data packet: the payload of a GET_SENSOR_DATA frame, streamed at the output
// rate or sent on request. Which fields it holds is the device's output configuration (bits
// of SET_TRANSMIT_DATA and of the GET_CONFIG register); the packet itself does not say.
//
// Fields in payload order, each present only when its bit is set (SENSORS.md; bit numbers and
// the last four fields from LP-Research's LpmsB2 library, the same firmware family, and bit 17
// = Euler angles also from an LPMS-ME1 driver on mbed):
//
//   field                      bit  float32 unit       int16 scale
//   timestamp counter          -    uint32, 400 Hz ticks (0.0025 s), always present, both modes
//   calibrated gyro [3]        12   rad/s              1000
//   calibrated accel [3]       11   g                  1000
//   magnetometer [3]           10   uT                 100
//   angular velocity [3]       16   rad/s              1000
//   quaternion [4] (w x y z)   18   -                  10000
//   Euler angles [3]           17   rad                10000
//   linear acceleration [3]    21   g                  1000
//   pressure                   9    kPa                100
//   altitude                   19   m                  10
//   temperature                13   degC               100
//   heave                      14   m                  1000
//
// Float32 by default; in 16-bit mode (bit 22 of the register, SET_LPBUS_DATA_MODE 1) every
// field but the timestamp is an int16 of value x scale.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace galio {

// Output field bits, as in SET_TRANSMIT_DATA and the GET_CONFIG register.
constexpr uint32_t kLpmsPressure = 1u << 9;
constexpr uint32_t kLpmsMagnetometer = 1u << 10;
constexpr uint32_t kLpmsAccel = 1u << 11;
constexpr uint32_t kLpmsGyro = 1u << 12;
constexpr uint32_t kLpmsTemperature = 1u << 13;
constexpr uint32_t kLpmsHeave = 1u << 14;
constexpr uint32_t kLpmsAngularVelocity = 1u << 16;
constexpr uint32_t kLpmsEuler = 1u << 17;
constexpr uint32_t kLpmsQuaternion = 1u << 18;
constexpr uint32_t kLpmsAltitude = 1u << 19;
constexpr uint32_t kLpmsLinearAccel = 1u << 21;
constexpr uint32_t kLpmsAllFields = kLpmsPressure | kLpmsMagnetometer | kLpmsAccel | kLpmsGyro |
                                    kLpmsTemperature | kLpmsHeave | kLpmsAngularVelocity |
                                    kLpmsEuler | kLpmsQuaternion | kLpmsAltitude | kLpmsLinearAccel;
// Register bits beside the fields: 16-bit mode, and the stream rate code in bits 0..2.
constexpr uint32_t kLpmsRegister16Bit = 1u << 22;
constexpr uint32_t kLpmsRegisterRateMask = 0x7;

// Timestamp counter period [s].
constexpr double kLpmsTickS = 0.0025;

// What the device sends in each data packet.
struct LpmsOutputFormat {
  uint32_t fields = kLpmsGyro | kLpmsAccel;  // kLpms* field bits; others are ignored
  bool int16 = false;                        // 16-bit mode instead of float32

  bool Has(uint32_t bit) const { return (fields & bit) != 0; }
  // Payload bytes of one data packet in this format.
  size_t PacketSize() const;
  // "float32: gyro accel quaternion", for messages.
  std::string Describe() const;
  bool operator==(const LpmsOutputFormat& o) const {
    return (fields & kLpmsAllFields) == (o.fields & kLpmsAllFields) && int16 == o.int16;
  }
};

// The output rates the device can be set to [Hz], and their register codes 0..6.
const std::vector<int>& LpmsStreamRates();
// Rate code of `hz`, or -1 when the device has no such rate.
int LpmsRateCode(int hz);

// The configuration register (GET_CONFIG reply): output format and stream rate.
struct LpmsConfigRegister {
  LpmsOutputFormat format;
  int stream_hz = 0;  // 0 when the rate code is not one of LpmsStreamRates()
};
LpmsConfigRegister DecodeLpmsConfigRegister(uint32_t value);
uint32_t EncodeLpmsConfigRegister(const LpmsOutputFormat& format, int stream_hz);

// One data packet in the device's units (table above); fields not enabled stay zero.
struct LpmsPacket {
  uint32_t timestamp = 0;                    // [ticks of kLpmsTickS]
  std::array<double, 3> gyro{};              // [rad/s] calibrated, sensor frame
  std::array<double, 3> accel{};             // [g] calibrated; -1 g on z lying flat
  std::array<double, 3> magnetometer{};      // [uT]
  std::array<double, 3> angular_velocity{};  // [rad/s]
  std::array<double, 4> quaternion{};        // w x y z
  std::array<double, 3> euler{};             // [rad]
  std::array<double, 3> linear_accel{};      // [g]
  double pressure = 0;                       // [kPa]
  double altitude = 0;                       // [m]
  double temperature = 0;                    // [degC]
  double heave = 0;                          // [m]
};

// Decodes a data packet's payload. False, with the reason in `error`, when its size is not
// `format`'s packet size.
bool DecodeLpmsPacket(const uint8_t* data, size_t size, const LpmsOutputFormat& format,
                      LpmsPacket* out, std::string* error = nullptr);

// The payload for `packet` in `format` (the simulator's side). In 16-bit mode values are
// rounded to the nearest step and clipped to the int16 range, as the device's own int16
// conversion would clip them.
std::vector<uint8_t> EncodeLpmsPacket(const LpmsPacket& packet, const LpmsOutputFormat& format);

}  // namespace galio
