#include "drivers/lpms/lpms_stream_encoder.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "drivers/lpms/lpbus_frame.h"
#include "drivers/lpms/lpms_commands.h"

namespace galio {

LpmsStreamEncoder::LpmsStreamEncoder(const LpmsEncoderConfig& config) : config_(config) {
  if (LpmsRateCode(config.stream_hz) < 0) {
    throw std::invalid_argument("LPMS-ME1 stream rate " + std::to_string(config.stream_hz) +
                                " Hz: the device offers 5, 10, 25, 50, 100, 200 or 400 Hz");
  }
  if (!config.format.Has(kLpmsGyro) || !config.format.Has(kLpmsAccel)) {
    throw std::invalid_argument("LPMS-ME1 output format " + config.format.Describe() +
                                " has no gyro or accel to carry IMU samples");
  }
}

std::vector<uint8_t> LpmsStreamEncoder::SessionStart() const {
  const uint16_t id = config_.sensor_id;
  std::vector<uint8_t> out = LpmsAckFrame(id);
  const std::vector<uint8_t> config =
      LpmsConfigReplyFrame(EncodeLpmsConfigRegister(config_.format, config_.stream_hz), id);
  out.insert(out.end(), config.begin(), config.end());
  const std::vector<uint8_t> ack = LpmsAckFrame(id);
  out.insert(out.end(), ack.begin(), ack.end());
  return out;
}

std::vector<uint8_t> LpmsStreamEncoder::DataFrame(const ImuSample& sample) const {
  const double ticks = (sample.t - config_.clock_offset_s) / kLpmsTickS;
  const double whole = std::round(ticks);
  if (!(whole >= 0 && whole <= 4294967295.0) || std::fabs(ticks - whole) * kLpmsTickS > 1e-6) {
    throw std::invalid_argument("IMU sample at t = " + std::to_string(sample.t) +
                                " s is not on the LPMS-ME1 timestamp counter's 2.5 ms grid");
  }
  LpbusFrame frame;
  frame.sensor_id = config_.sensor_id;
  frame.command = kLpbusGetSensorData;
  frame.data = EncodeLpmsPacket(
      LpmsPacketFromImu(sample, static_cast<uint32_t>(whole), config_.units), config_.format);
  return EncodeLpbusFrame(frame);
}

void WriteLpmsLog(const std::string& path, const std::vector<ImuSample>& samples,
                  const LpmsEncoderConfig& config) {
  const LpmsStreamEncoder encoder(config);
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  try {
    const std::vector<uint8_t> start = encoder.SessionStart();
    std::fwrite(start.data(), 1, start.size(), f);
    for (const ImuSample& s : samples) {
      const std::vector<uint8_t> frame = encoder.DataFrame(s);
      std::fwrite(frame.data(), 1, frame.size(), f);
    }
  } catch (...) {
    std::fclose(f);
    throw;
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) {
    throw std::runtime_error("write failed for '" + path + "' (disk full?)");
  }
}

}  // namespace galio
