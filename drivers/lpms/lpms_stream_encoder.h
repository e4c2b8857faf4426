// What an LPMS-ME1 sends, from ImuSample records (the simulator's side of lpms_stream_decoder):
// the replies of a configuration session as galio's serial source runs one (ACK of
// GOTO_COMMAND_MODE, the GET_CONFIG register, ACK of GOTO_STREAM_MODE), so that a log starts
// by saying its format, then one data packet per sample.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/lpms/lpms_units.h"

namespace galio {

struct LpmsEncoderConfig {
  LpmsOutputFormat format;  // gyro and accel must be in it; other fields are sent as zero
  int stream_hz = 400;      // one of LpmsStreamRates()
  uint16_t sensor_id = 1;
  LpmsUnits units;
  double clock_offset_s = 0.0;  // dataset time of timestamp counter 0 [s]
};

class LpmsStreamEncoder {
 public:
  // Throws std::invalid_argument for a rate the device does not have or a format without
  // gyro or accel.
  explicit LpmsStreamEncoder(const LpmsEncoderConfig& config);

  std::vector<uint8_t> SessionStart() const;
  // Throws std::invalid_argument when the sample's time is not on the counter's 2.5 ms grid
  // (within 1 us) or outside the counter's range.
  std::vector<uint8_t> DataFrame(const ImuSample& sample) const;

 private:
  LpmsEncoderConfig config_;
};

// SessionStart and every sample into `path`. Throws std::runtime_error naming the file when it
// cannot be written, std::invalid_argument as DataFrame.
void WriteLpmsLog(const std::string& path, const std::vector<ImuSample>& samples,
                  const LpmsEncoderConfig& config);

}  // namespace galio
