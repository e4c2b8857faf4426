#include "sensor_models/gnss/utc_time.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

namespace galio {
namespace {

// Days since 1970-01-01 of a proleptic Gregorian date: count 400-year eras of 146097 days
// starting on March 1st, so the leap day falls at the end of each counted year.
int64_t DaysFromCivil(int64_t y, int m, int d) {
  y -= m <= 2 ? 1 : 0;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const int64_t yoe = y - era * 400;                                    // [0, 399]
  const int64_t doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;  // [0, 365]
  const int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;            // [0, 146096]
  return era * 146097 + doe - 719468;
}

void CivilFromDays(int64_t z, int* year, int* month, int* day) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const int64_t doe = z - era * 146097;
  const int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const int64_t mp = (5 * doy + 2) / 153;
  *day = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  *month = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  *year = static_cast<int>(yoe + era * 400 + (*month <= 2 ? 1 : 0));
}

int DaysInMonth(int year, int month) {
  static const int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  return month == 2 && leap ? 29 : kDays[month - 1];
}

// Reads exactly `n` digits at text[*pos]; false when they are not digits.
bool ReadDigits(const std::string& text, size_t* pos, int n, int* value) {
  if (*pos + n > text.size()) return false;
  int v = 0;
  for (int i = 0; i < n; ++i) {
    const char c = text[*pos + i];
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    v = v * 10 + (c - '0');
  }
  *pos += n;
  *value = v;
  return true;
}

bool Expect(const std::string& text, size_t* pos, char c) {
  if (*pos >= text.size() || text[*pos] != c) return false;
  ++*pos;
  return true;
}

}  // namespace

UtcDateTime UnixToUtc(double unix_s) {
  const double days = std::floor(unix_s / 86400.0);
  UtcDateTime utc;
  CivilFromDays(static_cast<int64_t>(days), &utc.year, &utc.month, &utc.day);
  double sod = unix_s - days * 86400.0;
  if (sod >= 86400.0) sod = std::nextafter(86400.0, 0.0);  // rounding at the end of the day
  utc.hour = static_cast<int>(sod / 3600.0);
  utc.minute = static_cast<int>((sod - utc.hour * 3600.0) / 60.0);
  utc.second = sod - utc.hour * 3600.0 - utc.minute * 60.0;
  return utc;
}

double UtcToUnix(const UtcDateTime& u) {
  if (u.month < 1 || u.month > 12 || u.day < 1 || u.day > DaysInMonth(u.year, u.month) ||
      u.hour < 0 || u.hour > 23 || u.minute < 0 || u.minute > 59 || !(u.second >= 0) ||
      u.second >= 60.0) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "%04d-%02d-%02d %02d:%02d:%g", u.year, u.month, u.day, u.hour,
                  u.minute, u.second);
    throw std::runtime_error(std::string("UTC date/time out of range: ") + buf);
  }
  return static_cast<double>(DaysFromCivil(u.year, u.month, u.day)) * 86400.0 + u.hour * 3600.0 +
         u.minute * 60.0 + u.second;
}

double ParseIso8601Utc(const std::string& text) {
  const auto fail = [&text]() {
    return std::runtime_error("not an ISO 8601 time (YYYY-MM-DDTHH:MM:SS[.fff][Z]): '" + text +
                              "'");
  };
  UtcDateTime u;
  int sec = 0;
  size_t p = 0;
  if (!ReadDigits(text, &p, 4, &u.year) || !Expect(text, &p, '-') ||
      !ReadDigits(text, &p, 2, &u.month) || !Expect(text, &p, '-') ||
      !ReadDigits(text, &p, 2, &u.day)) {
    throw fail();
  }
  if (p >= text.size() || (text[p] != 'T' && text[p] != 't' && text[p] != ' ')) throw fail();
  ++p;
  if (!ReadDigits(text, &p, 2, &u.hour) || !Expect(text, &p, ':') ||
      !ReadDigits(text, &p, 2, &u.minute) || !Expect(text, &p, ':') ||
      !ReadDigits(text, &p, 2, &sec)) {
    throw fail();
  }
  double fraction = 0, scale = 0.1;
  if (p < text.size() && (text[p] == '.' || text[p] == ',')) {
    ++p;
    const size_t start = p;
    for (; p < text.size() && std::isdigit(static_cast<unsigned char>(text[p])); ++p) {
      fraction += (text[p] - '0') * scale;
      scale *= 0.1;
    }
    if (p == start) throw fail();
  }
  double offset_s = 0;
  if (p < text.size() && (text[p] == 'Z' || text[p] == 'z')) {
    ++p;
  } else if (p < text.size() && (text[p] == '+' || text[p] == '-')) {
    const double sign = text[p] == '+' ? 1.0 : -1.0;
    ++p;
    int oh = 0, om = 0;
    if (!ReadDigits(text, &p, 2, &oh)) throw fail();
    Expect(text, &p, ':');
    if (!ReadDigits(text, &p, 2, &om) || oh > 23 || om > 59) throw fail();
    offset_s = sign * (oh * 3600.0 + om * 60.0);
  }
  if (p != text.size()) throw fail();
  u.second = sec + fraction;
  try {
    return UtcToUnix(u) - offset_s;
  } catch (const std::runtime_error&) {
    throw fail();
  }
}

std::string FormatIso8601Utc(double unix_s, int decimals) {
  if (decimals < 0 || decimals > 9) throw std::runtime_error("FormatIso8601Utc: decimals 0..9");
  // Round once in integer units so that 59.9996 s becomes the next minute, not "60.000".
  const double scale = std::pow(10.0, decimals);
  const double ticks = std::round(unix_s * scale);
  const int64_t ticks_per_day = static_cast<int64_t>(86400.0 * scale);
  const int64_t t = static_cast<int64_t>(ticks);
  int64_t days = t / ticks_per_day, rem = t % ticks_per_day;
  if (rem < 0) rem += ticks_per_day, --days;
  int y, mo, d;
  CivilFromDays(days, &y, &mo, &d);
  const int64_t ticks_per_s = static_cast<int64_t>(scale);
  const int64_t sod = rem / ticks_per_s, frac = rem % ticks_per_s;
  char buf[64];
  int n = std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02d", y, mo, d,
                        static_cast<int>(sod / 3600), static_cast<int>(sod / 60 % 60),
                        static_cast<int>(sod % 60));
  if (decimals > 0) {
    n += std::snprintf(buf + n, sizeof(buf) - n, ".%0*lld", decimals, static_cast<long long>(frac));
  }
  std::snprintf(buf + n, sizeof(buf) - n, "Z");
  return buf;
}

GpsWeekTime GpsTimeToWeek(double gps_s) {
  GpsWeekTime w;
  const double weeks = std::floor(gps_s / kSecondsPerWeek);
  w.week = static_cast<int>(weeks);
  w.tow = gps_s - weeks * kSecondsPerWeek;
  return w;
}

}  // namespace galio
