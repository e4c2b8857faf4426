// UTC calendar time <-> unix seconds for the GNSS decoders, on the C library's own calendar
// (timegm / gmtime_r), so drivers need no calendar code of their own. Unix time counts no leap
// seconds; a receiver's 23:59:60 maps onto the next day's 00:00:00.
#pragma once

#include <optional>
#include <string>

namespace galio {

struct UtcDate {
  int year = 0, month = 0, day = 0;  // Gregorian, month 1..12, day 1..31
};

// Unix seconds of `date` at `seconds_of_day` [s, 0..86401). nullopt for an impossible date
// (31 April, month 13, ...).
std::optional<double> UtcToUnixSeconds(const UtcDate& date, double seconds_of_day);

// The calendar day after `date` (for time-only sentences that run past midnight).
UtcDate NextUtcDay(const UtcDate& date);

// "YYYY-MM-DDTHH:MM:SS.fffZ" with `decimals` (0..9) fraction digits, rounded once so that
// 59.9996 s reads as the next minute.
std::string FormatUtcIso8601(double unix_s, int decimals = 3);

// The GPS epoch 1980-01-06T00:00:00Z in unix seconds; GPS time runs ahead of UTC by the
// leap seconds the receiver reports (UBX NAV-TIMEGPS leapS).
constexpr double kGpsEpochUnixSeconds = 315964800.0;
constexpr double kSecondsPerGpsWeek = 604800.0;

}  // namespace galio
