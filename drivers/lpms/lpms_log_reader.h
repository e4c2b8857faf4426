// A recorded LPMS-ME1 stream (a serial capture, or the simulator's imu.lpbus) read whole
// through LpmsStreamDecoder.
#pragma once

#include <string>
#include <vector>

#include "drivers/lpms/lpms_stream_decoder.h"

namespace galio {

struct LpmsLog {
  std::vector<ImuSample> samples;
  LpmsDecodeCounters counters;
  LpmsOutputFormat format;  // the data packets' format at the end of the log
  int stream_hz = 0;        // from the log's last GET_CONFIG reply; 0: none
};

// Throws std::runtime_error naming the file when it cannot be read, when it has bytes but not
// one LP-BUS frame (not an LPMS log, or captured at the wrong baud rate), or when it has data
// packets but none of them fits the format (a log without GET_CONFIG reply whose format the
// caller did not set). An empty file gives no samples.
LpmsLog ReadLpmsLog(const std::string& path, const LpmsDecoderConfig& config = {});

}  // namespace galio
