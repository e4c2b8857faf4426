#include "drivers/lpms/lpms_data.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "drivers/lpms/lpbus_bytes.h"

namespace galio {
namespace {

// One field of the packet: its bit, its values in the packet struct, its int16 scale and a
// name for messages. Listed in payload order.
struct Field {
  uint32_t bit;
  int count;
  double scale;
  const char* name;
  double* (*values)(LpmsPacket*);
};

const Field kFields[] = {
    {kLpmsGyro, 3, 1000.0, "gyro", [](LpmsPacket* p) { return p->gyro.data(); }},
    {kLpmsAccel, 3, 1000.0, "accel", [](LpmsPacket* p) { return p->accel.data(); }},
    {kLpmsMagnetometer, 3, 100.0, "magnetometer",
     [](LpmsPacket* p) { return p->magnetometer.data(); }},
    {kLpmsAngularVelocity, 3, 1000.0, "angular_velocity",
     [](LpmsPacket* p) { return p->angular_velocity.data(); }},
    {kLpmsQuaternion, 4, 10000.0, "quaternion", [](LpmsPacket* p) { return p->quaternion.data(); }},
    {kLpmsEuler, 3, 10000.0, "euler", [](LpmsPacket* p) { return p->euler.data(); }},
    {kLpmsLinearAccel, 3, 1000.0, "linear_accel",
     [](LpmsPacket* p) { return p->linear_accel.data(); }},
    {kLpmsPressure, 1, 100.0, "pressure", [](LpmsPacket* p) { return &p->pressure; }},
    {kLpmsAltitude, 1, 10.0, "altitude", [](LpmsPacket* p) { return &p->altitude; }},
    {kLpmsTemperature, 1, 100.0, "temperature", [](LpmsPacket* p) { return &p->temperature; }},
    {kLpmsHeave, 1, 1000.0, "heave", [](LpmsPacket* p) { return &p->heave; }},
};

const int kRates[] = {5, 10, 25, 50, 100, 200, 400};  // register codes 0..6

int16_t ToInt16(double value, double scale) {
  const double v = std::round(value * scale);
  if (std::isnan(v)) return 0;
  return static_cast<int16_t>(std::clamp(v, -32768.0, 32767.0));
}

}  // namespace

size_t LpmsOutputFormat::PacketSize() const {
  size_t n = 4;
  for (const Field& f : kFields) {
    if (Has(f.bit)) n += static_cast<size_t>(f.count) * (int16 ? 2 : 4);
  }
  return n;
}

std::string LpmsOutputFormat::Describe() const {
  std::string s = int16 ? "int16:" : "float32:";
  for (const Field& f : kFields) {
    if (Has(f.bit)) s += std::string(" ") + f.name;
  }
  if ((fields & kLpmsAllFields) == 0) s += " timestamp only";
  return s;
}

const std::vector<int>& LpmsStreamRates() {
  static const std::vector<int> rates(std::begin(kRates), std::end(kRates));
  return rates;
}

int LpmsRateCode(int hz) {
  for (int i = 0; i < static_cast<int>(std::size(kRates)); ++i) {
    if (kRates[i] == hz) return i;
  }
  return -1;
}

LpmsConfigRegister DecodeLpmsConfigRegister(uint32_t value) {
  LpmsConfigRegister r;
  r.format.fields = value & kLpmsAllFields;
  r.format.int16 = (value & kLpmsRegister16Bit) != 0;
  const uint32_t code = value & kLpmsRegisterRateMask;
  r.stream_hz = code < std::size(kRates) ? kRates[code] : 0;
  return r;
}

uint32_t EncodeLpmsConfigRegister(const LpmsOutputFormat& format, int stream_hz) {
  const int code = LpmsRateCode(stream_hz);
  return (format.fields & kLpmsAllFields) | (format.int16 ? kLpmsRegister16Bit : 0u) |
         static_cast<uint32_t>(code < 0 ? 0 : code);
}

bool DecodeLpmsPacket(const uint8_t* data, size_t size, const LpmsOutputFormat& format,
                      LpmsPacket* out, std::string* error) {
  if (size != format.PacketSize()) {
    if (error) {
      *error = "data packet of " + std::to_string(size) + " bytes, " +
               std::to_string(format.PacketSize()) + " expected for " + format.Describe();
    }
    return false;
  }
  *out = LpmsPacket();
  out->timestamp = lpbus_bytes::U32(data);
  const uint8_t* p = data + 4;
  for (const Field& f : kFields) {
    if (!format.Has(f.bit)) continue;
    double* v = f.values(out);
    for (int i = 0; i < f.count; ++i) {
      if (format.int16) {
        v[i] = lpbus_bytes::I16(p) / f.scale;
        p += 2;
      } else {
        v[i] = lpbus_bytes::F32(p);
        p += 4;
      }
    }
  }
  return true;
}

std::vector<uint8_t> EncodeLpmsPacket(const LpmsPacket& packet, const LpmsOutputFormat& format) {
  std::vector<uint8_t> out;
  out.reserve(format.PacketSize());
  lpbus_bytes::PutU32(packet.timestamp, &out);
  LpmsPacket copy = packet;  // the field table hands out mutable pointers
  for (const Field& f : kFields) {
    if (!format.Has(f.bit)) continue;
    const double* v = f.values(&copy);
    for (int i = 0; i < f.count; ++i) {
      if (format.int16) {
        lpbus_bytes::PutI16(ToInt16(v[i], f.scale), &out);
      } else {
        lpbus_bytes::PutF32(static_cast<float>(v[i]), &out);
      }
    }
  }
  return out;
}

}  // namespace galio
