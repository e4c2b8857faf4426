// A live u-blox receiver on a serial port: bytes as they arrive, fixes as their epochs
// complete (one epoch late for NMEA, whose epochs end only when the next one begins).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/gnss/gnss_stream_decoder.h"
#include "drivers/serial/serial_port.h"

namespace galio {

class GnssSerialSource {
 public:
  // Throws std::runtime_error naming the device when it cannot be opened or configured.
  GnssSerialSource(const std::string& device, const SerialConfig& serial,
                   double start_time_utc_unix_s);

  // Waits at most the configured read timeout for bytes; returns the fixes they complete
  // (often none). Throws std::runtime_error when the device fails.
  std::vector<GnssFix> Poll();

  GnssDecodeCounters counters() const { return decoder_.counters(); }
  uint64_t bytes_read() const { return bytes_read_; }  // since opening
  SerialPort& port() { return port_; }

 private:
  SerialPort port_;
  GnssStreamDecoder decoder_;
  std::vector<uint8_t> buffer_;
  uint64_t bytes_read_ = 0;
};

}  // namespace galio
