#include "drivers/gnss/gnss_log_reader.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace galio {

GnssLog DecodeGnssLog(const std::string& path, double start_time_utc_unix_s) {
  const auto fail = [&path](const std::string& why) {
    return std::runtime_error("cannot read GNSS log '" + path + "': " + why);
  };
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw fail(std::strerror(errno));
  GnssStreamDecoder decoder(start_time_utc_unix_s);
  GnssLog log;
  std::vector<uint8_t> chunk(1 << 16);
  size_t total = 0;
  while (true) {
    const size_t n = std::fread(chunk.data(), 1, chunk.size(), file.get());
    if (n == 0) break;
    total += n;
    decoder.Feed(chunk.data(), n, &log.fixes);
  }
  if (std::ferror(file.get())) throw fail(std::strerror(errno));  // e.g. a directory
  decoder.Finish(&log.fixes);
  log.counters = decoder.counters();
  const GnssFramerCounters& f = log.counters.framer;
  if (total > 0 && f.nmea_sentences == 0 && f.ubx_frames == 0) {
    throw fail("no NMEA sentence or UBX frame in " + std::to_string(total) + " bytes");
  }
  return log;
}

std::vector<GnssFix> ReadGnssLog(const std::string& path, double start_time_utc_unix_s) {
  std::vector<GnssFix> fixes;
  for (const GnssFix& fix : DecodeGnssLog(path, start_time_utc_unix_s).fixes) {
    if (fix.mode >= 2) fixes.push_back(fix);
  }
  return fixes;
}

}  // namespace galio
