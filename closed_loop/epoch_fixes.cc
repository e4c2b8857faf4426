#include "closed_loop/epoch_fixes.h"

#include <cstdint>

#include "drivers/gnss/gnss_stream_decoder.h"

namespace galio {

std::vector<GnssFix> DecodeEpochFixes(const std::string& sentences, double start_time_utc_unix_s) {
  GnssStreamDecoder decoder(start_time_utc_unix_s);
  std::vector<GnssFix> all, with_position;
  decoder.Feed(reinterpret_cast<const uint8_t*>(sentences.data()), sentences.size(), &all);
  decoder.Finish(&all);
  for (const GnssFix& fix : all) {
    if (fix.mode >= 2) with_position.push_back(fix);
  }
  return with_position;
}

}  // namespace galio
