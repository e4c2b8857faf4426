// Bytes of an LPMS-ME1 (a serial port or a log of one) in, ImuSample records out:
// LpbusFramer -> replies and data packets -> device units to SI -> timestamp counter to the
// dataset clock. The packets do not say which fields they hold: the decoder starts from the
// configured format and follows every GET_CONFIG reply in the stream (galio's serial source
// asks for one when it configures the device, and the simulator writes one, so their logs
// describe themselves).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/lpms/lpbus_framer.h"
#include "drivers/lpms/lpms_commands.h"
#include "drivers/lpms/lpms_units.h"

namespace galio {

struct LpmsDecoderConfig {
  LpmsOutputFormat format;  // data packets' format until a GET_CONFIG reply says otherwise
  LpmsUnits units;
  // Dataset time of timestamp counter 0 [s]: t = clock_offset_s + counter x 0.0025 s.
  double clock_offset_s = 0.0;
  int sensor_id = -1;  // frames of other ids are skipped and counted; -1: any id
  LpbusFramerConfig framer;
};

struct LpmsDecodeCounters {
  LpbusFramerCounters framer;
  uint64_t samples = 0;              // ImuSamples delivered
  uint64_t data_packets = 0;         // data packets of the right size
  uint64_t wrong_size = 0;           // data packets whose size does not fit the format
  uint64_t without_imu = 0;          // data packets without gyro or accel in the format
  uint64_t non_finite = 0;           // gyro or accel NaN or infinite
  uint64_t time_not_increasing = 0;  // not after the previous sample (device restarted?)
  uint64_t acks = 0, nacks = 0, config_replies = 0;
  uint64_t other_frames = 0;  // other command numbers (replies to GET_STATUS, ...)
  uint64_t other_sensor = 0;  // frames of another sensor id
  std::string last_error;     // the last wrong-size packet's reason, for diagnostics

  // Two lines, for a command's stderr.
  std::string Summary() const;
};

class LpmsStreamDecoder {
 public:
  explicit LpmsStreamDecoder(const LpmsDecoderConfig& config = {});

  // Appends the samples these bytes complete to `samples` and, when given, every reply
  // (ACK, NACK, GET_CONFIG, others; not data packets) to `replies`.
  void Feed(const uint8_t* data, size_t size, std::vector<ImuSample>* samples,
            std::vector<LpmsReply>* replies = nullptr);
  // End of stream: a frame still open is counted as truncated (its bytes are rescanned).
  void Finish(std::vector<ImuSample>* samples, std::vector<LpmsReply>* replies = nullptr);

  const LpmsOutputFormat& format() const { return format_; }
  int stream_hz() const { return stream_hz_; }  // from the last GET_CONFIG reply; 0: unknown
  LpmsDecodeCounters counters() const;

 private:
  void Handle(const LpbusFrame& frame, std::vector<ImuSample>* samples,
              std::vector<LpmsReply>* replies);
  void HandleData(const LpbusFrame& frame, std::vector<ImuSample>* samples);

  LpmsDecoderConfig config_;
  LpbusFramer framer_;
  LpmsOutputFormat format_;
  int stream_hz_ = 0;
  // The counter extended past its 32-bit wrap (every 124 days): the previous raw value and
  // the extended one.
  bool have_time_ = false;
  uint32_t last_raw_ = 0;
  int64_t extended_ = 0;
  double last_t_ = 0.0;
  std::vector<LpbusFrame> frames_;  // scratch
  LpmsDecodeCounters counters_;     // framer counts filled on request
};

}  // namespace galio
