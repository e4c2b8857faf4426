#include "drivers/velodyne/vlp16_position_packet.h"

#include <stdexcept>
#include <variant>

#include "drivers/gnss/utc_clock.h"
#include "drivers/velodyne/vlp16_data_packet.h"

namespace galio {
namespace {

constexpr size_t kTimestampOffset = 198;
constexpr size_t kPpsOffset = 202;
constexpr size_t kNmeaOffset = 206;
constexpr size_t kNmeaMaxBytes = 128;

bool Fail(std::string* error, const std::string& why) {
  if (error) *error = why;
  return false;
}

}  // namespace

bool ParseVlp16PositionPacket(const uint8_t* data, size_t size, Vlp16PositionPacket* out,
                              std::string* error) {
  if (size != kVlp16PositionPacketSize) {
    return Fail(error, "position packet of " + std::to_string(size) + " bytes, expected 512");
  }
  Vlp16PositionPacket p;
  const uint8_t* t = data + kTimestampOffset;
  p.timestamp_us = static_cast<uint32_t>(t[0]) | (static_cast<uint32_t>(t[1]) << 8) |
                   (static_cast<uint32_t>(t[2]) << 16) | (static_cast<uint32_t>(t[3]) << 24);
  if (p.timestamp_us >= kMicrosecondsPerHour) {
    return Fail(error, "timestamp " + std::to_string(p.timestamp_us) + " us is past the hour");
  }
  const uint8_t pps = data[kPpsOffset];
  if (pps > 3) return Fail(error, "PPS status " + std::to_string(pps) + " (expected 0..3)");
  p.pps = static_cast<Vlp16PpsStatus>(pps);

  // The sentence runs to the first NUL, CR or LF within its 128 bytes.
  const char* text = reinterpret_cast<const char*>(data + kNmeaOffset);
  size_t n = 0;
  while (n < kNmeaMaxBytes && text[n] != '\0' && text[n] != '\r' && text[n] != '\n') ++n;
  p.nmea.assign(text, n);
  if (!p.nmea.empty()) {
    NmeaMessage message;
    if (ParseNmea(p.nmea, &message) != NmeaParseStatus::kOk) {
      p.nmea_malformed = true;
    } else if (const auto* rmc = std::get_if<NmeaRmc>(&message)) {
      p.rmc = *rmc;
      if (rmc->date && rmc->time_of_day) p.utc = UtcToUnixSeconds(*rmc->date, *rmc->time_of_day);
    } else if (const auto* gga = std::get_if<NmeaGga>(&message)) {
      p.gga = *gga;
    }
  }
  *out = std::move(p);
  return true;
}

std::vector<uint8_t> SerializeVlp16PositionPacket(uint32_t timestamp_us, Vlp16PpsStatus pps,
                                                  const std::string& nmea) {
  if (nmea.size() > kNmeaMaxBytes) {
    throw std::invalid_argument("NMEA sentence of " + std::to_string(nmea.size()) +
                                " bytes does not fit a position packet (128)");
  }
  std::vector<uint8_t> bytes(kVlp16PositionPacketSize, 0);
  for (int i = 0; i < 4; ++i) {
    bytes[kTimestampOffset + i] = static_cast<uint8_t>((timestamp_us >> (8 * i)) & 0xFF);
  }
  bytes[kPpsOffset] = static_cast<uint8_t>(pps);
  std::string sentence = nmea;
  if (!sentence.empty() && sentence.size() + 2 <= kNmeaMaxBytes) sentence += "\r\n";
  std::copy(sentence.begin(), sentence.end(), bytes.begin() + kNmeaOffset);
  return bytes;
}

}  // namespace galio
