#include "drivers/lpms/lpms_units.h"

namespace galio {

ImuSample ImuSampleFromLpms(const LpmsPacket& packet, double t, const LpmsUnits& units) {
  const double k = units.accel_is_minus_specific_force ? -units.g_mps2 : units.g_mps2;
  ImuSample s;
  s.t = t;
  for (int i = 0; i < 3; ++i) {
    s.gyro[i] = packet.gyro[i];
    s.accel[i] = k * packet.accel[i];
  }
  return s;
}

LpmsPacket LpmsPacketFromImu(const ImuSample& sample, uint32_t ticks, const LpmsUnits& units) {
  const double k = units.accel_is_minus_specific_force ? -units.g_mps2 : units.g_mps2;
  LpmsPacket p;
  p.timestamp = ticks;
  for (int i = 0; i < 3; ++i) {
    p.gyro[i] = sample.gyro[i];
    p.accel[i] = sample.accel[i] / k;
  }
  return p;
}

}  // namespace galio
