// The u-blox byte stream path as `galio decode gnss` and the serial source run it: GnssFramer
// -> NMEA and UBX parsers -> fix assembly. Beyond crashes, leaks and hangs it checks that
// chunking does not matter: the input fed in one piece and fed in pieces whose sizes the input
// itself chooses must give the same fixes and the same counters.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "drivers/gnss/gnss_stream_decoder.h"
#include "drivers/gnss/ubx_messages.h"

namespace {

bool Same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

bool SameFix(const galio::GnssFix& a, const galio::GnssFix& b) {
  return Same(a.t, b.t) && Same(a.utc, b.utc) && Same(a.latitude, b.latitude) &&
         Same(a.longitude, b.longitude) && Same(a.altitude_msl, b.altitude_msl) &&
         a.quality == b.quality && a.mode == b.mode && a.satellites == b.satellites &&
         Same(a.hdop, b.hdop) && Same(a.speed_mps, b.speed_mps);
}

// Checksummed messages are rare in random bytes: with its top bit set the first byte makes the
// rest a script of NMEA sentences (checksum added), UBX NAV frames (checksum added) and raw
// bytes, so that the parsers and the epoch assembly are reached.
std::vector<uint8_t> MessagesFrom(const uint8_t* data, size_t size) {
  static const uint8_t kNavIds[] = {0x07, 0x04, 0x20, 0x35};
  std::vector<uint8_t> out;
  size_t at = 0;
  while (at + 2 <= size) {
    const uint8_t kind = data[at];
    const size_t n = std::min<size_t>(data[at + 1], size - at - 2);
    at += 2;
    if (kind < 0x40) {
      out.insert(out.end(), data + at, data + at + n);
    } else if (kind < 0xC0) {
      std::string body;
      for (size_t i = 0; i < n; ++i) {
        const char c = static_cast<char>(data[at + i]);
        if (c >= 0x20 && c <= 0x7E && c != '$' && c != '*') body.push_back(c);
      }
      uint8_t x = 0;
      for (char c : body) x ^= static_cast<uint8_t>(c);
      char tail[8];
      std::snprintf(tail, sizeof(tail), "*%02X\r\n", x);
      const std::string sentence = "$" + body + tail;
      out.insert(out.end(), sentence.begin(), sentence.end());
    } else {
      const std::vector<uint8_t> payload(data + at, data + at + n);
      const std::vector<uint8_t> frame = galio::EncodeUbxFrame(0x01, kNavIds[kind & 3], payload);
      out.insert(out.end(), frame.begin(), frame.end());
    }
    at += n;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  // The first byte picks the piece sizes (1..64 bytes, varying) and whether the rest is the
  // stream itself or a script of messages.
  const unsigned chunk_seed = data[0];
  ++data;
  --size;
  std::vector<uint8_t> script;
  if (chunk_seed & 0x80) {
    script = MessagesFrom(data, size);
    data = script.data();
    size = script.size();
  }

  galio::GnssStreamDecoder whole;
  std::vector<galio::GnssFix> fixes_whole;
  whole.Feed(data, size, &fixes_whole);
  whole.Finish(&fixes_whole);

  galio::GnssStreamDecoder pieces;
  std::vector<galio::GnssFix> fixes_pieces;
  size_t at = 0;
  unsigned step = chunk_seed;
  while (at < size) {
    step = step * 1103515245u + 12345u;
    const size_t n = std::min<size_t>(size - at, 1 + (step >> 16) % (1 + chunk_seed % 64));
    pieces.Feed(data + at, n, &fixes_pieces);
    at += n;
  }
  pieces.Finish(&fixes_pieces);

  bool same = fixes_whole.size() == fixes_pieces.size() &&
              whole.counters().Summary() == pieces.counters().Summary();
  for (size_t i = 0; same && i < fixes_whole.size(); ++i) {
    same = SameFix(fixes_whole[i], fixes_pieces[i]);
  }
  if (!same) {
    std::fprintf(stderr,
                 "chunking changed the result:\nwhole:\n%s%zu fixes\npieces:\n%s%zu fixes\n",
                 whole.counters().Summary().c_str(), fixes_whole.size(),
                 pieces.counters().Summary().c_str(), fixes_pieces.size());
    std::abort();
  }
  return 0;
}
