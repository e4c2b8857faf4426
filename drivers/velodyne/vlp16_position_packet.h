// VLP-16 position packets (UDP port 8308, 512-byte payload; SENSORS.md "Velodyne VLP-16"):
// at byte 198 a uint32 timestamp [us past the top of the hour], byte 202 the PPS status
// (0 absent, 1 synchronizing, 2 locked, 3 error), from byte 206 the NMEA sentence the GPS
// receiver last sent ($GPRMC, or $GPGGA on some firmware), up to 128 bytes, NUL padded. Without
// a receiver the sentence is empty (as in the 2014 sample capture).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "drivers/gnss/nmea_parser.h"

namespace galio {

constexpr size_t kVlp16PositionPacketSize = 512;

enum class Vlp16PpsStatus : uint8_t { kAbsent = 0, kSynchronizing = 1, kLocked = 2, kError = 3 };

struct Vlp16PositionPacket {
  uint32_t timestamp_us = 0;  // [us] past the top of the hour
  Vlp16PpsStatus pps = Vlp16PpsStatus::kAbsent;
  std::string nmea;  // the sentence without CR LF; empty when none was sent
  // The sentence parsed with drivers/gnss/nmea_parser.h; neither when empty or malformed.
  std::optional<NmeaRmc> rmc;
  std::optional<NmeaGga> gga;
  bool nmea_malformed = false;  // a sentence was sent but did not parse (checksum, fields)
  // Unix seconds (UTC) of the RMC's date and time of day, when it carries both.
  std::optional<double> utc;
};

// Checks the size, timestamp and PPS byte and parses the sentence. On failure returns false
// and says why in *error (when given). A malformed sentence is not a failure: it is kept in
// `nmea` and flagged.
bool ParseVlp16PositionPacket(const uint8_t* data, size_t size, Vlp16PositionPacket* out,
                              std::string* error = nullptr);

// The 512 bytes of a position packet carrying `nmea` (at most 128 bytes; CR LF appended when it
// fits). Throws std::invalid_argument for a longer sentence.
std::vector<uint8_t> SerializeVlp16PositionPacket(uint32_t timestamp_us, Vlp16PpsStatus pps,
                                                  const std::string& nmea);

}  // namespace galio
