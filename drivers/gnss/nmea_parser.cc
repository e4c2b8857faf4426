#include "drivers/gnss/nmea_parser.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace galio {
namespace {

// Thrown inside this file only: the message of a malformed field.
struct FieldError {
  std::string what;
};

bool IsDigits(const std::string& s, size_t begin, size_t end) {
  if (begin >= end || end > s.size()) return false;
  for (size_t i = begin; i < end; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
  }
  return true;
}

// Plain decimal numbers only: strtod alone would also take "inf", "nan" and hex.
bool IsDecimal(const std::string& s) {
  size_t i = s[0] == '-' || s[0] == '+' ? 1 : 0;
  bool digits = false, point = false;
  for (; i < s.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(s[i]))) {
      digits = true;
    } else if (s[i] == '.' && !point) {
      point = true;
    } else {
      return false;
    }
  }
  return digits;
}

class Fields {
 public:
  Fields(std::vector<std::string> f) : f_(std::move(f)) {}
  size_t size() const { return f_.size(); }
  const std::string& operator[](size_t i) const {
    static const std::string kEmpty;
    return i < f_.size() ? f_[i] : kEmpty;
  }
  [[noreturn]] void Fail(size_t i, const char* what) const {
    throw FieldError{"field " + std::to_string(i) + " ('" + (*this)[i] + "'): " + what};
  }

  std::optional<double> Double(size_t i) const {
    const std::string& s = (*this)[i];
    if (s.empty()) return std::nullopt;
    if (!IsDecimal(s)) Fail(i, "not a number");
    // A long enough digit string is a valid decimal that overflows a double.
    const double value = std::strtod(s.c_str(), nullptr);
    if (!std::isfinite(value)) Fail(i, "number out of range");
    return value;
  }
  std::optional<int> Int(size_t i) const {
    const std::string& s = (*this)[i];
    if (s.empty()) return std::nullopt;
    if (!IsDigits(s, 0, s.size()) || s.size() > 9) Fail(i, "not a whole number");
    return std::atoi(s.c_str());
  }
  char Char(size_t i) const {
    const std::string& s = (*this)[i];
    if (s.size() > 1) Fail(i, "not one character");
    return s.empty() ? 0 : s[0];
  }

  // hhmmss[.ss...] -> seconds since midnight.
  std::optional<double> TimeOfDay(size_t i) const {
    const std::string& s = (*this)[i];
    if (s.empty()) return std::nullopt;
    if (!IsDigits(s, 0, 6) || (s.size() > 6 && (s[6] != '.' || !IsDigits(s, 7, s.size())))) {
      Fail(i, "not hhmmss.ss");
    }
    const int hh = std::atoi(s.substr(0, 2).c_str()), mm = std::atoi(s.substr(2, 2).c_str());
    const double ss = std::strtod(s.c_str() + 4, nullptr);
    if (hh > 23 || mm > 59 || ss >= 61.0) Fail(i, "time out of range");  // 60.x: leap second
    return hh * 3600.0 + mm * 60.0 + ss;
  }

  // ddmmyy.
  std::optional<UtcDate> Date(size_t i) const {
    const std::string& s = (*this)[i];
    if (s.empty()) return std::nullopt;
    if (s.size() != 6 || !IsDigits(s, 0, 6)) Fail(i, "not ddmmyy");
    UtcDate d;
    d.day = std::atoi(s.substr(0, 2).c_str());
    d.month = std::atoi(s.substr(2, 2).c_str());
    const int yy = std::atoi(s.substr(4, 2).c_str());
    d.year = yy >= 80 ? 1900 + yy : 2000 + yy;  // GPS began in 1980
    if (d.day < 1 || d.day > 31 || d.month < 1 || d.month > 12) Fail(i, "date out of range");
    return d;
  }

  // (d)ddmm.mmmm at i and its hemisphere at i + 1; both empty: not reported.
  std::optional<double> Angle(size_t i, char positive, char negative, int max_deg) const {
    const std::string& s = (*this)[i];
    const std::string& h = (*this)[i + 1];
    if (s.empty() && h.empty()) return std::nullopt;
    const size_t dot = s.find('.');
    const size_t int_end = dot == std::string::npos ? s.size() : dot;
    // ddmm (latitude) or dddmm (longitude): at most three digits of degrees, so a long digit
    // string cannot wrap around into a plausible angle.
    if (int_end < 3 || int_end > 5 || !IsDigits(s, 0, int_end) ||
        (dot != std::string::npos && dot + 1 < s.size() && !IsDigits(s, dot + 1, s.size()))) {
      Fail(i, "not (d)ddmm.mmmm");
    }
    // Degrees are the digits before the two of whole minutes; read separately, so that the
    // minutes keep every decimal the receiver sent.
    const double deg = std::atoi(s.substr(0, int_end - 2).c_str());
    const double minutes = std::strtod(s.c_str() + int_end - 2, nullptr);
    if (minutes >= 60.0 || deg + minutes / 60.0 > max_deg) Fail(i, "angle out of range");
    if (h.size() != 1 || (h[0] != positive && h[0] != negative)) Fail(i + 1, "bad hemisphere");
    const double value = deg + minutes / 60.0;
    return h[0] == negative ? -value : value;
  }

  std::optional<NmeaPosition> Position(size_t i) const {
    const std::optional<double> lat = Angle(i, 'N', 'S', 90);
    const std::optional<double> lon = Angle(i + 2, 'E', 'W', 180);
    if (lat.has_value() != lon.has_value()) Fail(lat ? i + 2 : i, "latitude without longitude");
    if (!lat) return std::nullopt;
    return NmeaPosition{*lat, *lon};
  }

  bool Status(size_t i) const {
    const char c = Char(i);
    if (c != 'A' && c != 'V') Fail(i, "status is not A or V");
    return c == 'A';
  }

  void Require(size_t n) const {
    if (f_.size() < n) {
      throw FieldError{std::to_string(f_.size()) + " fields, expected at least " +
                       std::to_string(n)};
    }
  }

 private:
  std::vector<std::string> f_;
};

NmeaGga ParseGga(const Fields& f) {
  f.Require(12);
  NmeaGga g;
  g.time_of_day = f.TimeOfDay(1);
  g.position = f.Position(2);
  g.quality = f.Int(6).value_or(0);
  g.satellites = f.Int(7);
  g.hdop = f.Double(8);
  g.altitude_msl = f.Double(9);
  g.geoid_separation = f.Double(11);
  return g;
}

NmeaRmc ParseRmc(const Fields& f) {
  f.Require(10);
  NmeaRmc r;
  r.time_of_day = f.TimeOfDay(1);
  r.active = f.Status(2);
  r.position = f.Position(3);
  r.speed_knots = f.Double(7);
  r.course_deg = f.Double(8);
  r.date = f.Date(9);
  r.mode = f.Char(12);
  return r;
}

NmeaGsa ParseGsa(const Fields& f) {
  f.Require(18);
  NmeaGsa g;
  g.selection = f.Char(1);
  const std::optional<int> mode = f.Int(2);
  if (!mode || *mode < 1 || *mode > 3) f.Fail(2, "fix mode is not 1, 2 or 3");
  g.fix_mode = *mode;
  for (size_t i = 3; i < 15; ++i) {
    if (const std::optional<int> id = f.Int(i)) g.used_ids.push_back(*id);
  }
  g.pdop = f.Double(15);
  g.hdop = f.Double(16);
  g.vdop = f.Double(17);
  g.system_id = f.Int(18);
  return g;
}

NmeaGsv ParseGsv(const Fields& f) {
  f.Require(4);
  NmeaGsv g;
  const std::optional<int> count = f.Int(1), number = f.Int(2), in_view = f.Int(3);
  if (!count || !number || !in_view || *number < 1 || *number > *count) {
    f.Fail(2, "bad message number or count");
  }
  g.message_count = *count;
  g.message_number = *number;
  g.satellites_in_view = *in_view;
  const size_t groups = (f.size() - 4) / 4;
  if ((f.size() - 4) % 4 > 1) f.Fail(f.size() - 1, "incomplete satellite group");
  for (size_t k = 0; k < groups; ++k) {
    const size_t i = 4 + 4 * k;
    NmeaGsvSatellite s;
    const std::optional<int> id = f.Int(i);
    if (!id) f.Fail(i, "satellite id missing");
    s.id = *id;
    s.elevation_deg = f.Int(i + 1);
    s.azimuth_deg = f.Int(i + 2);
    s.snr_dbhz = f.Int(i + 3);
    g.satellites.push_back(s);
  }
  if ((f.size() - 4) % 4 == 1) g.signal_id = f.Int(f.size() - 1);
  return g;
}

NmeaVtg ParseVtg(const Fields& f) {
  f.Require(9);
  NmeaVtg v;
  v.course_true_deg = f.Double(1);
  v.course_magnetic_deg = f.Double(3);
  v.speed_knots = f.Double(5);
  v.speed_kmh = f.Double(7);
  v.mode = f.Char(9);
  return v;
}

NmeaGll ParseGll(const Fields& f) {
  f.Require(7);
  NmeaGll g;
  g.position = f.Position(1);
  g.time_of_day = f.TimeOfDay(5);
  g.active = f.Status(6);
  g.mode = f.Char(7);
  return g;
}

bool ChecksumOk(const std::string& s, size_t star) {
  if (star + 3 != s.size()) return false;
  unsigned x = 0;
  for (size_t i = 1; i < star; ++i) x ^= static_cast<unsigned char>(s[i]);
  char* end = nullptr;
  const std::string hex = s.substr(star + 1);
  const unsigned long given = std::strtoul(hex.c_str(), &end, 16);
  return end == hex.c_str() + 2 && given == x;
}

template <class T>
NmeaParseStatus Store(T message, const std::string& talker, NmeaMessage* out) {
  message.talker = talker;
  *out = std::move(message);
  return NmeaParseStatus::kOk;
}

}  // namespace

NmeaParseStatus ParseNmea(const std::string& sentence, NmeaMessage* out, std::string* error) {
  std::string s = sentence;
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  const auto malformed = [&](const std::string& why) {
    if (error) *error = why;
    return NmeaParseStatus::kMalformed;
  };
  const size_t star = s.rfind('*');
  if (s.empty() || s[0] != '$' || star == std::string::npos) return malformed("not $...*hh");
  if (!ChecksumOk(s, star)) return malformed("bad checksum");

  std::vector<std::string> parts;
  size_t begin = 1;
  for (size_t i = 1; i <= star; ++i) {
    if (i == star || s[i] == ',') {
      parts.push_back(s.substr(begin, i - begin));
      begin = i + 1;
    }
  }
  const std::string& address = parts[0];
  if (!address.empty() && address[0] == 'P') return NmeaParseStatus::kUnsupported;
  if (address.size() != 5 || !std::isupper(static_cast<unsigned char>(address[0])) ||
      !std::isupper(static_cast<unsigned char>(address[1]))) {
    return malformed("bad address '" + address + "'");
  }
  const std::string talker = address.substr(0, 2), type = address.substr(2);
  const Fields f(std::move(parts));
  try {
    if (type == "GGA") return Store(ParseGga(f), talker, out);
    if (type == "RMC") return Store(ParseRmc(f), talker, out);
    if (type == "GSA") return Store(ParseGsa(f), talker, out);
    if (type == "GSV") return Store(ParseGsv(f), talker, out);
    if (type == "VTG") return Store(ParseVtg(f), talker, out);
    if (type == "GLL") return Store(ParseGll(f), talker, out);
  } catch (const FieldError& e) {
    return malformed(type + " " + e.what);
  }
  return NmeaParseStatus::kUnsupported;
}

}  // namespace galio
