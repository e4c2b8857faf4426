// GnssFramer: NMEA and UBX interleaved as a receiver sends them, split at every chunk size,
// with garbage, truncated frames, bad checksums and overlong lines in between: every intact
// message comes out once and in order, everything else is counted, nothing crashes or hangs.
#include "drivers/gnss/gnss_framer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace galio {
namespace {

const std::string kLog = std::string(GALIO_SOURCE_DIR) + "/../shared/data/gnss/neo-m8n-nmea.log";

// A UBX frame built here, independently of the library: Fletcher-8 over class..payload.
std::string UbxFrame(uint8_t cls, uint8_t id, const std::string& payload) {
  std::string f = {'\xB5',
                   '\x62',
                   static_cast<char>(cls),
                   static_cast<char>(id),
                   static_cast<char>(payload.size() & 0xFF),
                   static_cast<char>(payload.size() >> 8)};
  f += payload;
  uint8_t a = 0, b = 0;
  for (size_t i = 2; i < f.size(); ++i) {
    a = static_cast<uint8_t>(a + static_cast<uint8_t>(f[i]));
    b = static_cast<uint8_t>(b + a);
  }
  return f + static_cast<char>(a) + static_cast<char>(b);
}

// A message as the framer should deliver it, for comparisons.
std::string Key(const GnssFrame& f) {
  if (f.kind == GnssFrame::Kind::kNmea) return "N " + f.nmea;
  return "U " + std::to_string(f.ubx_class) + " " + std::to_string(f.ubx_id) + " " +
         std::string(f.payload.begin(), f.payload.end());
}
std::string NmeaKey(const std::string& line) {
  return "N " + line.substr(0, line.find_first_of("\r\n"));
}
std::string UbxKey(uint8_t cls, uint8_t id, const std::string& payload) {
  return "U " + std::to_string(cls) + " " + std::to_string(id) + " " + payload;
}

struct Framed {
  std::vector<std::string> keys;
  GnssFramerCounters counters;
};

Framed Frame(const std::string& stream, size_t chunk, const GnssFramerConfig& config = {}) {
  GnssFramer framer(config);
  std::vector<GnssFrame> frames;
  for (size_t at = 0; at < stream.size(); at += chunk) {
    framer.Feed(stream.substr(at, chunk), &frames);
  }
  framer.Finish(&frames);
  Framed r;
  for (const GnssFrame& f : frames) r.keys.push_back(Key(f));
  r.counters = framer.counters();
  return r;
}

std::vector<std::string> LogSentences() {
  std::ifstream in(kLog, std::ios::binary);
  EXPECT_TRUE(in.good()) << kLog;
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] == '$') out.push_back(line + "\n");  // line keeps its CR
  }
  return out;
}

// Payload bytes without '$' and 0xB5, so that a cut frame's remains start no message.
std::string QuietPayload(std::mt19937* rng, size_t n) {
  std::uniform_int_distribution<int> byte(0, 0x7F);
  std::string p;
  while (p.size() < n) {
    const int b = byte(*rng);
    if (b != '$') p += static_cast<char>(b);
  }
  return p;
}

// The log's sentences with a UBX frame after every third, as (bytes, expected key) pairs.
std::vector<std::pair<std::string, std::string>> Messages(std::mt19937* rng) {
  std::vector<std::pair<std::string, std::string>> m;
  std::uniform_int_distribution<int> size(0, 120);
  int k = 0;
  for (const std::string& s : LogSentences()) {
    m.emplace_back(s, NmeaKey(s));
    if (++k % 3 == 0) {
      const std::string payload = QuietPayload(rng, size(*rng));
      const uint8_t id = static_cast<uint8_t>(0x40 + k % 32);  // neither '$' nor 0xB5
      m.emplace_back(UbxFrame(0x01, id, payload), UbxKey(0x01, id, payload));
    }
  }
  return m;
}

TEST(GnssFramer, RealLogGivesEverySentence) {
  const std::vector<std::string> sentences = LogSentences();
  std::ifstream in(kLog, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const Framed r = Frame(bytes.str(), 4096);
  // The comment line "# Notes: $GLGSV  for GLONASS sats, and $GPGSV for GNSS sats" holds two
  // '$': one sentence cut by the next '$', one line without a checksum.
  ASSERT_EQ(r.keys.size(), sentences.size());
  for (size_t i = 0; i < sentences.size(); ++i) EXPECT_EQ(r.keys[i], NmeaKey(sentences[i]));
  EXPECT_EQ(r.counters.nmea_sentences, sentences.size());
  EXPECT_EQ(r.counters.nmea_truncated, 1u);
  EXPECT_EQ(r.counters.nmea_malformed, 1u);
  EXPECT_EQ(r.counters.nmea_bad_checksum, 0u);
  EXPECT_GT(r.counters.garbage_bytes, 100u);  // the other comment lines
}

TEST(GnssFramer, EveryChunkSizeGivesTheSameMessages) {
  std::mt19937 rng(7);
  std::string stream;
  std::vector<std::string> expected;
  const auto messages = Messages(&rng);
  ASSERT_GE(messages.size(), 31u) << "too few sentences in " << kLog;
  for (size_t i = 0; i < 30; ++i) {
    stream += messages[i].first;
    expected.push_back(messages[i].second);
    if (i % 4 == 1) stream += "junk\r\n\xB5\x01";  // garbage, a lone sync byte
  }
  // A payload holding a sync pair, '$' and line ends must not split its frame.
  const std::string tricky = std::string("\xB5\x62\x01\x07$GPGGA\r\n", 12) + std::string(80, 'x');
  stream += UbxFrame(0x01, 0x07, tricky);
  expected.push_back(UbxKey(0x01, 0x07, tricky));
  stream += UbxFrame(0x0A, 0x04, "");  // empty payload
  expected.push_back(UbxKey(0x0A, 0x04, ""));
  stream += messages[30].first;
  expected.push_back(messages[30].second);

  const Framed whole = Frame(stream, stream.size());
  ASSERT_EQ(whole.keys, expected);
  for (size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    const Framed r = Frame(stream, chunk);
    ASSERT_EQ(r.keys, expected) << "chunk " << chunk;
    ASSERT_EQ(r.counters.garbage_bytes, whole.counters.garbage_bytes) << "chunk " << chunk;
    ASSERT_EQ(r.counters.skipped(), 0u) << "chunk " << chunk;
  }
}

TEST(GnssFramer, RandomGarbageBetweenMessagesIsSkipped) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 40);
  std::string stream;
  std::vector<std::string> expected;
  size_t garbage = 0;
  for (const auto& [bytes, key] : Messages(&rng)) {
    const int n = length(rng);
    for (int i = 0; i < n; ++i) stream += static_cast<char>(byte(rng));
    garbage += n;
    stream += bytes;
    expected.push_back(key);
  }
  ASSERT_GT(garbage, 5000u);
  std::uniform_int_distribution<size_t> chunk(1, 700);
  GnssFramer framer;
  std::vector<GnssFrame> frames;
  for (size_t at = 0; at < stream.size();) {
    const size_t n = std::min(chunk(rng), stream.size() - at);
    framer.Feed(stream.substr(at, n), &frames);
    at += n;
  }
  framer.Finish(&frames);
  std::vector<std::string> keys;
  for (const GnssFrame& f : frames) keys.push_back(Key(f));
  EXPECT_EQ(keys, expected);
  EXPECT_GT(framer.counters().garbage_bytes, garbage / 3);
}

TEST(GnssFramer, RandomBytesYieldOnlyCheckedMessages) {
  // Bytes drawn mostly from the framing characters, to reach every state and transition.
  std::mt19937 rng(3);
  const std::string alphabet = std::string("$*\r\n,GPA0123456789ABCDEF\xB5\x62\x01\x07\x00", 30);
  std::uniform_int_distribution<size_t> pick(0, alphabet.size() - 1);
  std::uniform_int_distribution<int> any(0, 255), mode(0, 3);
  std::string stream;
  for (int i = 0; i < 1000000; ++i) {
    stream += mode(rng) == 0 ? static_cast<char>(any(rng)) : alphabet[pick(rng)];
  }
  const Framed r = Frame(stream, 997);
  // Whatever comes out must be a well-formed message with a correct checksum.
  for (const std::string& k : r.keys) {
    if (k[0] == 'N') {
      const std::string s = k.substr(2);
      ASSERT_GE(s.size(), 4u);
      uint8_t x = 0;
      for (size_t i = 1; i + 3 < s.size(); ++i) x ^= static_cast<uint8_t>(s[i]);
      EXPECT_EQ(std::stoi(s.substr(s.size() - 2), nullptr, 16), x) << s;
    }
  }
  const GnssFramerCounters& c = r.counters;
  EXPECT_GT(c.garbage_bytes, 0u);
  EXPECT_GT(c.nmea_truncated + c.nmea_malformed + c.nmea_bad_checksum, 1000u);
  EXPECT_GT(c.ubx_bad_checksum + c.ubx_overlong, 100u);
}

TEST(GnssFramer, TruncatedMessagesAreCountedAndTheRestSurvive) {
  std::mt19937 rng(5);
  std::string stream;
  std::vector<std::string> expected;
  int cut_nmea = 0, cut_ubx = 0;
  const auto messages = Messages(&rng);
  for (size_t i = 0; i < messages.size(); ++i) {
    const std::string& bytes = messages[i].first;
    if (i % 5 == 2 || i + 1 == messages.size()) {
      // Cut inside: NMEA before its line feed, UBX after its header and before its checksum
      // (the frame then claims the following bytes and fails its checksum, or meets the end
      // of the stream).
      const bool ubx = bytes[0] == '\xB5';
      std::uniform_int_distribution<size_t> at(ubx ? 6 : 1, bytes.size() - 2);
      stream += bytes.substr(0, at(rng));
      ++(ubx ? cut_ubx : cut_nmea);
    } else {
      stream += bytes;
      expected.push_back(messages[i].second);
    }
  }
  ASSERT_GT(cut_ubx, 5);
  ASSERT_GT(cut_nmea, 5);
  const Framed r = Frame(stream, 61);
  EXPECT_EQ(r.keys, expected);
  const GnssFramerCounters& c = r.counters;
  EXPECT_EQ(c.nmea_truncated, static_cast<uint64_t>(cut_nmea));
  EXPECT_EQ(c.ubx_bad_checksum + c.ubx_truncated, static_cast<uint64_t>(cut_ubx));
  EXPECT_EQ(c.skipped(), static_cast<uint64_t>(cut_nmea + cut_ubx));
}

TEST(GnssFramer, BadChecksumsAreCounted) {
  const std::string good = "$GNVTG,,T,,M,0.117,N,0.216,K,A*3F\r\n";
  std::string wrong_digit = good;
  wrong_digit[good.find('*') + 2] = 'E';
  std::string wrong_body = good;
  wrong_body[8] = 'X';
  std::string ubx = UbxFrame(0x01, 0x07, std::string(92, '\x11'));
  std::string ubx_body = ubx, ubx_ck = ubx;
  ubx_body[40] = '\x12';
  ubx_ck.back() = static_cast<char>(ubx_ck.back() + 1);
  const std::string lower = "$GNVTG,,T,,M,0.117,N,0.216,K,A*3f\r\n";  // hex digits in lower case
  const Framed r =
      Frame(good + wrong_digit + ubx_body + good + wrong_body + ubx_ck + ubx + lower, 9);
  const std::vector<std::string> expected = {
      NmeaKey(good), NmeaKey(good), UbxKey(0x01, 0x07, std::string(92, '\x11')), NmeaKey(lower)};
  EXPECT_EQ(r.keys, expected);
  EXPECT_EQ(r.counters.nmea_bad_checksum, 2u);
  EXPECT_EQ(r.counters.ubx_bad_checksum, 2u);
  EXPECT_EQ(r.counters.skipped(), 4u);
}

TEST(GnssFramer, OverlongLinesAndLengthsAreSkipped) {
  const std::string good = "$GNVTG,,T,,M,0.117,N,0.216,K,A*3F\r\n";
  std::string body = "GPTXT," + std::string(300, 'a');
  uint8_t x = 0;
  for (char c : body) x ^= static_cast<uint8_t>(c);
  char ck[4];
  std::snprintf(ck, sizeof(ck), "%02X", x);
  const std::string long_sentence = "$" + body + "*" + ck + "\r\n";  // valid, 310 characters
  const std::string endless = "$" + std::string(100000, 'b');        // no line end at all
  const std::string huge_ubx = std::string("\xB5\x62\x02\x15\xFF\xFF", 6) + "tail";
  const std::string stream = long_sentence + good + endless + "\r\n" + good + huge_ubx + good;

  const Framed r = Frame(stream, 1000);
  EXPECT_EQ(r.keys, std::vector<std::string>(3, NmeaKey(good)));
  EXPECT_EQ(r.counters.nmea_overlong, 2u);
  EXPECT_EQ(r.counters.ubx_overlong, 1u);
  EXPECT_EQ(r.counters.skipped(), 3u);

  GnssFramerConfig longer;
  longer.max_nmea_length = 400;
  const Framed r2 = Frame(long_sentence + good, 7, longer);
  EXPECT_EQ(r2.keys, (std::vector<std::string>{NmeaKey(long_sentence), NmeaKey(good)}));
}

TEST(GnssFramer, EndOfStreamKeepsAWholeLastSentence) {
  // A log whose last line lost its line end still yields it; a cut one is counted.
  const Framed whole = Frame("$GNVTG,,T,,M,0.117,N,0.216,K,A*3F", 5);
  EXPECT_EQ(whole.keys, std::vector<std::string>{"N $GNVTG,,T,,M,0.117,N,0.216,K,A*3F"});
  const Framed cut = Frame("$GNVTG,,T,,M,0.117,N,0.2", 5);
  EXPECT_TRUE(cut.keys.empty());
  EXPECT_EQ(cut.counters.nmea_truncated, 1u);
  // A UBX frame cut by the end of the stream, holding a whole sentence after its header.
  const Framed ubx = Frame(
      std::string("\xB5\x62\x01\x07\x40\x00", 6) + "$GNVTG,,T,,M,0.117,N,0.216,K,A*3F\r\n", 3);
  EXPECT_EQ(ubx.keys, std::vector<std::string>{"N $GNVTG,,T,,M,0.117,N,0.216,K,A*3F"});
  EXPECT_EQ(ubx.counters.ubx_truncated, 1u);
}

}  // namespace
}  // namespace galio
