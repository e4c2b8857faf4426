// ParseNmea on arbitrary sentences. Most inputs are given a correct checksum first, so that
// the fuzzer spends its time in the field parsers rather than at the checksum. Accepted
// sentences must hold what the parser promises: positions within +/-90 and +/-180 deg, times
// of day within a day (a leap second allowed), finite numbers.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <variant>

#include "drivers/gnss/nmea_parser.h"

namespace {

void Check(bool ok, const char* what, const std::string& sentence) {
  if (ok) return;
  std::fprintf(stderr, "accepted %s: %s\n", what, sentence.c_str());
  std::abort();
}

template <class Message>
void CheckPosition(const Message& m, const std::string& s) {
  if (!m.position) return;
  Check(std::isfinite(m.position->latitude) && std::fabs(m.position->latitude) <= 90.0,
        "a latitude out of range", s);
  Check(std::isfinite(m.position->longitude) && std::fabs(m.position->longitude) <= 180.0,
        "a longitude out of range", s);
}

template <class Message>
void CheckTime(const Message& m, const std::string& s) {
  if (m.time_of_day) {
    Check(*m.time_of_day >= 0 && *m.time_of_day < 86401.0, "a time of day out of range", s);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool fix_checksum = data[0] & 1;
  std::string sentence(reinterpret_cast<const char*>(data + 1), size - 1);
  if (fix_checksum) {
    // "$" body "*hh" with the body's XOR: only what the framer would pass (printable ASCII).
    std::string body;
    for (char c : sentence) {
      if (c >= 0x20 && c <= 0x7E && c != '$' && c != '*') body.push_back(c);
    }
    uint8_t x = 0;
    for (char c : body) x ^= static_cast<uint8_t>(c);
    char tail[4];
    std::snprintf(tail, sizeof(tail), "*%02X", x);
    sentence = "$" + body + tail;
  }
  galio::NmeaMessage message;
  std::string error;
  if (galio::ParseNmea(sentence, &message, &error) != galio::NmeaParseStatus::kOk) return 0;
  if (const auto* m = std::get_if<galio::NmeaGga>(&message)) {
    CheckPosition(*m, sentence);
    CheckTime(*m, sentence);
    if (m->hdop) Check(std::isfinite(*m->hdop), "a non-finite HDOP", sentence);
    if (m->altitude_msl) Check(std::isfinite(*m->altitude_msl), "a non-finite altitude", sentence);
  } else if (const auto* m = std::get_if<galio::NmeaRmc>(&message)) {
    CheckPosition(*m, sentence);
    CheckTime(*m, sentence);
  } else if (const auto* m = std::get_if<galio::NmeaGll>(&message)) {
    CheckPosition(*m, sentence);
    CheckTime(*m, sentence);
  }
  return 0;
}
