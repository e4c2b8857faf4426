#include "drivers/gnss/utc_clock.h"

#include <time.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

namespace galio {

std::optional<double> UtcToUnixSeconds(const UtcDate& date, double seconds_of_day) {
  if (date.month < 1 || date.month > 12 || date.day < 1 || date.day > 31 ||
      !(seconds_of_day >= 0.0 && seconds_of_day < 86401.0)) {
    return std::nullopt;
  }
  struct tm t = {};
  t.tm_year = date.year - 1900;
  t.tm_mon = date.month - 1;
  t.tm_mday = date.day;
  const time_t midnight = timegm(&t);
  // timegm normalises 31 April to 1 May; a changed day means the date did not exist.
  if (t.tm_mday != date.day || t.tm_mon != date.month - 1) return std::nullopt;
  return static_cast<double>(midnight) + seconds_of_day;
}

UtcDate NextUtcDay(const UtcDate& date) {
  struct tm t = {};
  t.tm_year = date.year - 1900;
  t.tm_mon = date.month - 1;
  t.tm_mday = date.day + 1;
  timegm(&t);
  return UtcDate{t.tm_year + 1900, t.tm_mon + 1, t.tm_mday};
}

std::string FormatUtcIso8601(double unix_s, int decimals) {
  if (decimals < 0) decimals = 0;
  if (decimals > 9) decimals = 9;
  int64_t scale = 1;
  for (int i = 0; i < decimals; ++i) scale *= 10;
  const int64_t ticks = std::llround(unix_s * static_cast<double>(scale));
  int64_t seconds = ticks / scale, fraction = ticks % scale;
  if (fraction < 0) fraction += scale, --seconds;
  const time_t whole = static_cast<time_t>(seconds);
  struct tm t = {};
  gmtime_r(&whole, &t);
  char buf[64];
  int n = std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02d", t.tm_year + 1900,
                        t.tm_mon + 1, t.tm_mday, t.tm_hour, t.tm_min, t.tm_sec);
  if (decimals > 0) {
    n += std::snprintf(buf + n, sizeof(buf) - n, ".%0*lld", decimals,
                       static_cast<long long>(fraction));
  }
  std::snprintf(buf + n, sizeof(buf) - n, "Z");
  return buf;
}

}  // namespace galio
