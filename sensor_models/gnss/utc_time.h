// UTC calendar time, ISO 8601 text and GPS time, all from unix seconds (UTC, no leap seconds
// counted, as POSIX time is).
#pragma once

#include <string>

namespace galio {

// 1980-01-06T00:00:00Z, the start of GPS week 0, in unix seconds.
constexpr double kGpsEpochUnix = 315964800.0;
// GPS - UTC [s]: 18 since 2017-01-01 (IERS Bulletin C); no leap second has been added since.
// A constant offset, so dates before 2017 come out wrong by the missing leap seconds.
constexpr double kGpsMinusUtcSeconds = 18.0;
constexpr double kSecondsPerWeek = 604800.0;

struct UtcDateTime {
  int year = 1970, month = 1, day = 1;  // Gregorian calendar
  int hour = 0, minute = 0;
  double second = 0;  // [s] 0 <= second < 60
};

UtcDateTime UnixToUtc(double unix_s);
// Throws std::runtime_error for fields out of range.
double UtcToUnix(const UtcDateTime& utc);

// Parses "YYYY-MM-DDTHH:MM:SS[.fff][Z|+hh:mm|-hh:mm]" (a space may replace the 'T'; a missing
// zone means UTC) into unix seconds. Throws std::runtime_error naming the text when malformed.
double ParseIso8601Utc(const std::string& text);
// "YYYY-MM-DDTHH:MM:SS.fffZ" with `decimals` (0..9) fraction digits, rounded.
std::string FormatIso8601Utc(double unix_s, int decimals = 3);

// Continuous GPS time [s] since the GPS epoch, and back.
inline double UnixToGpsTime(double unix_s) { return unix_s - kGpsEpochUnix + kGpsMinusUtcSeconds; }
inline double GpsTimeToUnix(double gps_s) { return gps_s + kGpsEpochUnix - kGpsMinusUtcSeconds; }

struct GpsWeekTime {
  int week = 0;      // full week number since 1980-01-06 (not rolled over at 1024)
  double tow = 0.0;  // time of week [s]
};
GpsWeekTime GpsTimeToWeek(double gps_s);

}  // namespace galio
