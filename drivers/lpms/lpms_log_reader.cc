#include "drivers/lpms/lpms_log_reader.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace galio {

LpmsLog ReadLpmsLog(const std::string& path, const LpmsDecoderConfig& config) {
  const auto fail = [&](const std::string& why) {
    return std::runtime_error("LPMS log '" + path + "': " + why);
  };
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw fail(std::string("cannot open: ") + std::strerror(errno));
  LpmsStreamDecoder decoder(config);
  LpmsLog log;
  std::vector<uint8_t> buffer(1 << 16);
  uint64_t bytes = 0;
  size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0) {
    bytes += n;
    decoder.Feed(buffer.data(), n, &log.samples);
  }
  const bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (read_error) throw fail("read error");
  decoder.Finish(&log.samples);
  log.counters = decoder.counters();
  log.format = decoder.format();
  log.stream_hz = decoder.stream_hz();
  if (bytes > 0 && log.counters.framer.frames == 0) {
    throw fail(std::to_string(bytes) +
               " bytes without one LP-BUS frame (not an LPMS log, or the wrong baud rate)");
  }
  if (log.counters.wrong_size > 0 && log.counters.data_packets == 0) {
    throw fail(std::to_string(log.counters.wrong_size) +
               " data packets, none of the expected format: " + log.counters.last_error);
  }
  return log;
}

}  // namespace galio
