// NMEA 0183 sentences of a GNSS receiver (any talker: GP GPS, GL GLONASS, GA Galileo,
// GB/BD BeiDou, GN combined, ...): GGA, RMC, GSA, GSV, VTG, GLL, as NMEA 4.x and the u-blox M8
// receiver description define them. An empty field is "not reported" (std::nullopt), which is
// how receivers without a fix send their sentences; a field that is present but not a valid
// value makes the whole sentence malformed.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "drivers/gnss/utc_clock.h"

namespace galio {

struct NmeaPosition {
  double latitude = 0;   // [deg] WGS84, north positive
  double longitude = 0;  // [deg] east positive
};

// Fix data: time, position, quality, altitude.
struct NmeaGga {
  std::string talker;                 // "GN", "GP", ...
  std::optional<double> time_of_day;  // [s] since midnight UTC
  std::optional<NmeaPosition> position;
  int quality = 0;                // 0 invalid, 1 GPS, 2 DGPS, 4 RTK fixed, 5 float, 6 DR
  std::optional<int> satellites;  // used (capped at 12 by NMEA 4.0 receivers)
  std::optional<double> hdop;
  std::optional<double> altitude_msl;      // [m]
  std::optional<double> geoid_separation;  // [m] ellipsoid minus mean sea level
};

// Recommended minimum: time, date, status, position, speed and course over ground.
struct NmeaRmc {
  std::string talker;
  std::optional<double> time_of_day;  // [s]
  bool active = false;                // status 'A' valid, 'V' warning (no fix)
  std::optional<NmeaPosition> position;
  std::optional<double> speed_knots;
  std::optional<double> course_deg;  // true, clockwise from north; empty at low speed
  std::optional<UtcDate> date;       // two-digit years 80..99 are 19xx, 00..79 20xx
  char mode = 0;                     // NMEA 2.3+: A autonomous, D differential, N none; 0 absent
};

// DOP and satellites used; one sentence per system on multi-GNSS receivers.
struct NmeaGsa {
  std::string talker;
  char selection = 'A';       // A automatic 2D/3D, M manual
  int fix_mode = 1;           // 1 no fix, 2 2D, 3 3D
  std::vector<int> used_ids;  // satellite ids in the solution (up to 12 per sentence)
  std::optional<double> pdop, hdop, vdop;
  std::optional<int> system_id;  // NMEA 4.1: 1 GPS, 2 GLONASS, 3 Galileo, 4 BeiDou
};

struct NmeaGsvSatellite {
  int id = 0;
  std::optional<int> elevation_deg, azimuth_deg, snr_dbhz;  // C/N0 empty when not tracked
};

// Satellites in view: one of `message_count` sentences of four satellites each.
struct NmeaGsv {
  std::string talker;
  int message_count = 1, message_number = 1;
  int satellites_in_view = 0;
  std::vector<NmeaGsvSatellite> satellites;
  std::optional<int> signal_id;  // NMEA 4.1
};

// Course and speed over ground.
struct NmeaVtg {
  std::string talker;
  std::optional<double> course_true_deg, course_magnetic_deg;
  std::optional<double> speed_knots, speed_kmh;
  char mode = 0;  // as RMC; 0 absent
};

// Geographic position with time.
struct NmeaGll {
  std::string talker;
  std::optional<NmeaPosition> position;
  std::optional<double> time_of_day;  // [s]
  bool active = false;                // 'A' valid, 'V' invalid
  char mode = 0;
};

using NmeaMessage = std::variant<NmeaGga, NmeaRmc, NmeaGsa, NmeaGsv, NmeaVtg, NmeaGll>;

enum class NmeaParseStatus {
  kOk,
  kUnsupported,  // well formed, another sentence type (ZDA, TXT, proprietary PUBX, ...)
  kMalformed,    // bad checksum, missing fields or a field that is not a valid value
};

// Parses "$<address>,<fields>*hh" (trailing CR LF allowed); verifies the checksum. On
// kMalformed `error` (when given) says which field.
NmeaParseStatus ParseNmea(const std::string& sentence, NmeaMessage* out,
                          std::string* error = nullptr);

}  // namespace galio
