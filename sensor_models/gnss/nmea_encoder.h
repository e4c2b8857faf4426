// NMEA 0183 output of one receiver epoch, as a u-blox NEO-M8N writes it by default (NMEA 4.0,
// GPS + GLONASS): RMC, VTG, GGA, GSA (one per system), GSV (GP then GL), GLL, each
// "$<body>*hh\r\n". Formats follow the M8 receiver description and a real NEO-M8N log
// (shared/data/gnss/neo-m8n-nmea.log): ddmm.mmmmm / dddmm.mmmmm, hhmmss.ss, HDOP to 0.01,
// altitude and geoid separation to 0.1 m, speed in knots to 0.001, GGA satellites capped at 12.
// A small parser for GGA and RMC and a checksum verifier serve the tests.
#pragma once

#include <optional>
#include <string>

#include "sensor_models/gnss/gps_receiver_model.h"

namespace galio {

// Two upper-case hex digits: XOR of the bytes of `body` (the text between '$' and '*').
std::string NmeaChecksum(const std::string& body);
// "$" + body + "*hh\r\n".
std::string NmeaSentence(const std::string& body);
// True for "$body*hh" with a correct checksum; a trailing "\r\n" is allowed.
bool VerifyNmeaChecksum(const std::string& sentence);

// All sentences of one epoch; unix_utc [s] is the epoch's UTC time (start time + epoch.t).
std::string EncodeNmea(const GpsEpoch& epoch, double unix_utc);

struct GgaFields {
  std::string talker;          // "GN", "GP", ...
  double utc_time_of_day = 0;  // [s] since midnight UTC
  bool has_position = false;   // position fields present
  double latitude = 0;         // [deg]
  double longitude = 0;        // [deg]
  int quality = 0;
  int satellites = 0;
  double hdop = 0;
  double altitude_msl = 0;      // [m]
  double geoid_separation = 0;  // [m]
};

struct RmcFields {
  std::string talker;
  double utc_time_of_day = 0;  // [s]
  bool active = false;         // status 'A' (valid) rather than 'V'
  bool has_position = false;
  double latitude = 0, longitude = 0;  // [deg]
  double speed_knots = 0;
  std::optional<double> course_deg;  // empty field at low speed
  int day = 0, month = 0, year = 0;  // year as 2000 + yy
  char mode = 'N';                   // A autonomous, D differential, N no fix, ...
};

// Parse one sentence (checksum verified); nullopt when malformed or of another type.
std::optional<GgaFields> ParseGga(const std::string& sentence);
std::optional<RmcFields> ParseRmc(const std::string& sentence);

}  // namespace galio
