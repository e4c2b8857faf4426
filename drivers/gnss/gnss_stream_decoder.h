// Bytes of a u-blox receiver (a log file or a serial port) in, GnssFix records out:
// GnssFramer -> ParseNmea / ParseUbx -> GnssFixAssembler, with what each stage skipped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/gnss/gnss_fix_assembler.h"
#include "drivers/gnss/gnss_framer.h"

namespace galio {

struct GnssDecodeCounters {
  GnssFramerCounters framer;
  uint64_t nmea_parsed = 0;
  uint64_t nmea_unsupported = 0;  // other sentence types (ZDA, TXT, PUBX, ...)
  uint64_t nmea_malformed = 0;    // checksum right, fields wrong
  uint64_t ubx_parsed = 0;
  uint64_t ubx_unsupported = 0;  // other classes and ids
  uint64_t ubx_malformed = 0;    // known message, wrong payload length
  GnssAssemblyCounters assembly;
  std::string last_error;  // the last malformed message's reason, for diagnostics

  // One line per stage, for a command's stderr.
  std::string Summary() const;
};

class GnssStreamDecoder {
 public:
  explicit GnssStreamDecoder(double start_time_utc_unix_s = 0.0,
                             const GnssFramerConfig& framer = {})
      : framer_(framer), assembler_(start_time_utc_unix_s) {}

  // Appends the fixes these bytes complete to `out`.
  void Feed(const uint8_t* data, size_t size, std::vector<GnssFix>* out);
  // End of stream: the last epoch's fix, if any.
  void Finish(std::vector<GnssFix>* out);

  GnssDecodeCounters counters() const;

 private:
  void Handle(const GnssFrame& frame, std::vector<GnssFix>* out);

  GnssFramer framer_;
  GnssFixAssembler assembler_;
  std::vector<GnssFrame> frames_;  // scratch
  GnssDecodeCounters counters_;    // parse counts; framer and assembly filled on request
};

}  // namespace galio
