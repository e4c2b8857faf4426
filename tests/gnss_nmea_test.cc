// NMEA parsing (GGA, RMC, GSA, GSV, VTG, GLL, any talker, empty fields, malformed fields),
// NMEA epochs to fixes (dates carried across midnight, no-fix epochs, 2D), and the UTC helpers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "drivers/gnss/gnss_stream_decoder.h"
#include "drivers/gnss/nmea_parser.h"
#include "drivers/gnss/utc_clock.h"
#include "sensor_models/gnss/utc_time.h"

namespace galio {
namespace {

// "$body*hh" with the checksum computed here.
std::string Sentence(const std::string& body) {
  unsigned x = 0;
  for (char c : body) x ^= static_cast<unsigned char>(c);
  char ck[3];
  std::snprintf(ck, sizeof(ck), "%02X", x);
  return "$" + body + "*" + ck;
}

template <class T>
T ParseAs(const std::string& body) {
  NmeaMessage m;
  std::string error;
  EXPECT_EQ(ParseNmea(Sentence(body) + "\r\n", &m, &error), NmeaParseStatus::kOk)
      << body << ": " << error;
  EXPECT_TRUE(std::holds_alternative<T>(m)) << body;
  return std::holds_alternative<T>(m) ? std::get<T>(m) : T{};
}

NmeaParseStatus Status(const std::string& sentence, std::string* error = nullptr) {
  NmeaMessage m;
  return ParseNmea(sentence, &m, error);
}

TEST(GnssNmea, GgaWithFixAndWithout) {
  const auto g =
      ParseAs<NmeaGga>("GNGGA,171926.00,4404.14063,N,12118.85478,W,1,12,0.91,1147.2,M,-21.3,M,,");
  EXPECT_EQ(g.talker, "GN");
  ASSERT_TRUE(g.time_of_day && g.position);
  EXPECT_DOUBLE_EQ(*g.time_of_day, 17 * 3600 + 19 * 60 + 26);
  EXPECT_NEAR(g.position->latitude, 44 + 4.14063 / 60, 1e-12);
  EXPECT_NEAR(g.position->longitude, -(121 + 18.85478 / 60), 1e-12);
  EXPECT_EQ(g.quality, 1);
  EXPECT_EQ(g.satellites, 12);
  EXPECT_EQ(g.hdop, 0.91);
  EXPECT_EQ(g.altitude_msl, 1147.2);
  EXPECT_EQ(g.geoid_separation, -21.3);

  // u-blox before its first fix: every field empty but quality, count and HDOP.
  const auto none = ParseAs<NmeaGga>("GPGGA,,,,,,0,00,99.99,,,,,,");
  EXPECT_FALSE(none.time_of_day || none.position || none.altitude_msl);
  EXPECT_EQ(none.quality, 0);
  EXPECT_EQ(none.satellites, 0);
  EXPECT_EQ(none.hdop, 99.99);
  // Southern and eastern hemispheres, fractional seconds, three-digit degrees.
  const auto se =
      ParseAs<NmeaGga>("GAGGA,000001.37,3352.12800,S,15112.60000,E,2,08,1.2,5.0,M,,M,,");
  EXPECT_EQ(se.talker, "GA");
  EXPECT_NEAR(*se.time_of_day, 1.37, 1e-12);
  EXPECT_NEAR(se.position->latitude, -(33 + 52.128 / 60), 1e-12);
  EXPECT_NEAR(se.position->longitude, 151 + 12.6 / 60, 1e-12);
  EXPECT_FALSE(se.geoid_separation.has_value());
}

TEST(GnssNmea, RmcTimeDateSpeedCourse) {
  const auto r =
      ParseAs<NmeaRmc>("GBRMC,171926.00,A,4404.14063,N,12118.85478,W,10.117,45.25,180315,,,D");
  EXPECT_EQ(r.talker, "GB");
  EXPECT_TRUE(r.active);
  ASSERT_TRUE(r.date.has_value());
  EXPECT_EQ(r.date->year, 2015);
  EXPECT_EQ(r.date->month, 3);
  EXPECT_EQ(r.date->day, 18);
  EXPECT_EQ(r.speed_knots, 10.117);
  EXPECT_EQ(r.course_deg, 45.25);
  EXPECT_EQ(r.mode, 'D');
  // No fix: status V, no position, speed or course; NMEA 2.2 receivers send no mode field.
  const auto v = ParseAs<NmeaRmc>("GPRMC,081530.00,V,,,,,,,010399,,");
  EXPECT_FALSE(v.active);
  EXPECT_FALSE(v.position || v.speed_knots || v.course_deg);
  EXPECT_EQ(v.date->year, 1999);
  EXPECT_EQ(v.mode, 0);
}

TEST(GnssNmea, GsaGsvVtgGll) {
  const auto a = ParseAs<NmeaGsa>("GNGSA,A,3,67,83,76,82,68,,,,,,,,1.56,0.91,1.27");
  EXPECT_EQ(a.fix_mode, 3);
  EXPECT_EQ(a.used_ids, (std::vector<int>{67, 83, 76, 82, 68}));
  EXPECT_EQ(a.pdop, 1.56);
  EXPECT_EQ(a.hdop, 0.91);
  EXPECT_EQ(a.vdop, 1.27);
  EXPECT_FALSE(a.system_id.has_value());
  const auto a41 = ParseAs<NmeaGsa>("GNGSA,A,2,01,,,,,,,,,,,,9.9,1.0,9.9,1");  // NMEA 4.1
  EXPECT_EQ(a41.fix_mode, 2);
  EXPECT_EQ(a41.system_id, 1);

  const auto s = ParseAs<NmeaGsv>("GLGSV,3,3,10,83,27,309,29,84,01,353,");
  EXPECT_EQ(s.talker, "GL");
  EXPECT_EQ(s.message_count, 3);
  EXPECT_EQ(s.message_number, 3);
  EXPECT_EQ(s.satellites_in_view, 10);
  ASSERT_EQ(s.satellites.size(), 2u);
  EXPECT_EQ(s.satellites[0].id, 83);
  EXPECT_EQ(s.satellites[0].elevation_deg, 27);
  EXPECT_EQ(s.satellites[0].azimuth_deg, 309);
  EXPECT_EQ(s.satellites[0].snr_dbhz, 29);
  EXPECT_FALSE(s.satellites[1].snr_dbhz.has_value());  // not tracked
  const auto s41 = ParseAs<NmeaGsv>("GPGSV,1,1,01,12,05,034,,7");
  EXPECT_EQ(s41.signal_id, 7);

  const auto t = ParseAs<NmeaVtg>("GNVTG,12.5,T,,M,0.117,N,0.216,K,A");
  EXPECT_EQ(t.course_true_deg, 12.5);
  EXPECT_FALSE(t.course_magnetic_deg.has_value());
  EXPECT_EQ(t.speed_knots, 0.117);
  EXPECT_EQ(t.speed_kmh, 0.216);
  EXPECT_EQ(t.mode, 'A');

  const auto l = ParseAs<NmeaGll>("GNGLL,4404.14066,N,12118.85481,W,171925.00,A,A");
  EXPECT_TRUE(l.active);
  EXPECT_NEAR(l.position->latitude, 44 + 4.14066 / 60, 1e-12);
  EXPECT_DOUBLE_EQ(*l.time_of_day, 17 * 3600 + 19 * 60 + 25);
  const auto lv = ParseAs<NmeaGll>("GNGLL,,,,,081530.00,V,N");
  EXPECT_FALSE(lv.active || lv.position);
}

TEST(GnssNmea, MalformedAndUnsupported) {
  std::string error;
  for (const std::string& body : std::vector<std::string>{
           "GPGGA,171926.00,44x4.14063,N,12118.85478,W,1,12,0.91,1147.2,M,-21.3,M,,",
           "GPGGA,171926.00,4404.14063,X,12118.85478,W,1,12,0.91,1147.2,M,-21.3,M,,",
           "GPGGA,171926.00,4460.00000,N,12118.85478,W,1,12,0.91,1147.2,M,-21.3,M,,",
           // Too many degree digits: atoi would wrap 4294967306 round to a plausible 10 deg.
           "GPGGA,171926.00,429496730600.000,N,12118.85478,W,1,12,0.91,1147.2,M,-21.3,M,,",
           "GPGGA,171926.00,4404.14063,N,,,1,12,0.91,1147.2,M,-21.3,M,,",
           "GPGGA,251926.00,4404.14063,N,12118.85478,W,1,12,0.91,1147.2,M,-21.3,M,,",
           "GPGGA,171926.00,4404.14063,N,12118.85478,W,1,12,inf,1147.2,M,-21.3,M,,",
           // A plain decimal that overflows a double (found by the fuzzer).
           "GPGGA,171926.00,4404.14063,N,12118.85478,W,1,12," + std::string(400, '4') +
               ",1147.2,M,-21.3,M,,",
           "GPGGA,171926.00,4404.14063,N",
           "GPRMC,171926.00,X,4404.14063,N,12118.85478,W,0.1,,180315,,,A",
           "GPRMC,171926.00,A,4404.14063,N,12118.85478,W,0.1,,181315,,,A",
           "GPGSA,A,4,01,,,,,,,,,,,,1.0,1.0,1.0",
           "GPGSV,2,3,05,01,02,003,04",
           "gpGGA,171926.00,,,,,0,00,99.99,,,,,,",
       }) {
    EXPECT_EQ(Status(Sentence(body), &error), NmeaParseStatus::kMalformed) << body;
    EXPECT_FALSE(error.empty()) << body;
  }
  EXPECT_EQ(Status("$GNVTG,,T,,M,0.117,N,0.216,K,A*3E", &error), NmeaParseStatus::kMalformed);
  EXPECT_EQ(error, "bad checksum");
  EXPECT_EQ(Status("$GNVTG,,T,,M,0.117,N,0.216,K,A*3F\r\n"), NmeaParseStatus::kOk);
  EXPECT_EQ(Status(Sentence("GPZDA,171926.00,18,03,2015,00,00")), NmeaParseStatus::kUnsupported);
  EXPECT_EQ(Status(Sentence("PUBX,00,171926.00,4404.14063,N")), NmeaParseStatus::kUnsupported);
  EXPECT_EQ(Status(Sentence("GPTXT,01,01,02,ANTSTATUS=OK")), NmeaParseStatus::kUnsupported);
}

std::vector<GnssFix> DecodeText(const std::string& text, double start = 0) {
  GnssStreamDecoder decoder(start);
  std::vector<GnssFix> fixes;
  decoder.Feed(reinterpret_cast<const uint8_t*>(text.data()), text.size(), &fixes);
  decoder.Finish(&fixes);
  return fixes;
}

TEST(GnssNmea, DateCarriesToGgaOnlyEpochsAcrossMidnight) {
  std::string text = Sentence("GPGGA,235958.00,4404.14063,N,12118.85478,W,1,08,1.0,1.0,M,0.0,M,,") +
                     "\r\n";  // before any date: dropped
  text += Sentence("GPRMC,235959.00,A,4404.14063,N,12118.85478,W,0.0,,311224,,,A") + "\r\n";
  text += Sentence("GPGGA,235959.00,4404.14063,N,12118.85478,W,1,08,1.0,1.0,M,0.0,M,,") + "\r\n";
  text += Sentence("GPGGA,000000.00,4404.14063,N,12118.85478,W,1,08,1.0,1.0,M,0.0,M,,") + "\r\n";
  text += Sentence("GPGGA,000001.50,4404.14063,N,12118.85478,W,1,08,1.0,1.0,M,0.0,M,,") + "\r\n";
  const double start = ParseIso8601Utc("2024-12-31T23:00:00Z");
  const std::vector<GnssFix> fixes = DecodeText(text, start);
  ASSERT_EQ(fixes.size(), 3u);
  EXPECT_DOUBLE_EQ(fixes[0].utc, ParseIso8601Utc("2024-12-31T23:59:59Z"));
  EXPECT_DOUBLE_EQ(fixes[1].utc, ParseIso8601Utc("2025-01-01T00:00:00Z"));
  EXPECT_DOUBLE_EQ(fixes[2].utc, ParseIso8601Utc("2025-01-01T00:00:01.5Z"));
  EXPECT_DOUBLE_EQ(fixes[2].t, 3601.5);
  EXPECT_EQ(fixes[2].mode, 3);  // no GSA: 3D because GGA has an altitude
}

TEST(GnssNmea, NoFixTwoDAndRmcOnlyEpochs) {
  std::string text;
  // No fix: passed on with mode 0 and quality 0.
  text += Sentence("GNRMC,081530.00,V,,,,,,,010324,,,N") + "\r\n";
  text += Sentence("GNGGA,081530.00,,,,,0,00,99.99,,,,,,") + "\r\n";
  text += Sentence("GNGSA,A,1,,,,,,,,,,,,,99.99,99.99,99.99") + "\r\n";
  // 2D by GSA although GGA prints an altitude (the held one).
  text += Sentence("GNRMC,081531.00,A,4404.14063,N,12118.85478,W,1.944,90.0,010324,,,A") + "\r\n";
  text +=
      Sentence("GNGGA,081531.00,4404.14063,N,12118.85478,W,1,03,2.50,1147.2,M,-21.3,M,,") + "\r\n";
  text += Sentence("GNGSA,A,2,01,11,31,,,,,,,,,,3.10,2.50,1.80") + "\r\n";
  // RMC and VTG only: a 2D position, speed from RMC, course from VTG.
  text += Sentence("GNRMC,081532.00,A,4404.14063,N,12118.85478,W,1.944,,010324,,,A") + "\r\n";
  text += Sentence("GNVTG,91.5,T,,M,1.944,N,3.600,K,A") + "\r\n";
  const std::vector<GnssFix> fixes = DecodeText(text);
  ASSERT_EQ(fixes.size(), 3u);
  EXPECT_EQ(fixes[0].mode, 0);
  EXPECT_EQ(fixes[0].quality, 0);
  EXPECT_TRUE(std::isnan(fixes[0].speed_mps));
  EXPECT_EQ(fixes[1].mode, 2);
  EXPECT_EQ(fixes[1].satellites, 3);
  EXPECT_EQ(fixes[1].hdop, 2.5);
  EXPECT_EQ(fixes[1].vdop, 1.8);
  EXPECT_NEAR(fixes[1].speed_mps, 1.944 * 1852 / 3600, 1e-12);
  EXPECT_EQ(fixes[1].course_deg, 90.0);
  EXPECT_EQ(fixes[2].mode, 2);
  EXPECT_EQ(fixes[2].quality, 1);
  EXPECT_NEAR(fixes[2].latitude, 44 + 4.14063 / 60, 1e-12);
  EXPECT_EQ(fixes[2].course_deg, 91.5);
  EXPECT_EQ(fixes[2].hdop, 99.0);  // reported by none of its sentences
}

TEST(GnssNmea, UtcHelpersAgreeWithTheSimulatorsCalendar) {
  EXPECT_FALSE(UtcToUnixSeconds(UtcDate{2023, 2, 29}, 0).has_value());
  EXPECT_FALSE(UtcToUnixSeconds(UtcDate{2024, 4, 31}, 0).has_value());
  EXPECT_FALSE(UtcToUnixSeconds(UtcDate{2024, 13, 1}, 0).has_value());
  EXPECT_TRUE(UtcToUnixSeconds(UtcDate{2024, 2, 29}, 0).has_value());
  const UtcDate next = NextUtcDay(UtcDate{2024, 2, 29});
  EXPECT_EQ(next.month, 3);
  EXPECT_EQ(next.day, 1);
  // sensor_models/gnss/utc_time has its own calendar code: both must agree.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> when(0, 4102444800.0);  // 1970..2100
  for (int i = 0; i < 2000; ++i) {
    const double t = std::round(when(rng) * 1000) / 1000 + (i % 7 == 0 ? 0.9996 : 0);
    const std::string ours = FormatUtcIso8601(t, 3);
    EXPECT_EQ(ours, FormatIso8601Utc(t, 3));
    const UtcDateTime u = UnixToUtc(std::floor(t));
    const double sod = u.hour * 3600.0 + u.minute * 60.0 + u.second + (t - std::floor(t));
    EXPECT_NEAR(*UtcToUnixSeconds(UtcDate{u.year, u.month, u.day}, sod), t, 1e-6) << ours;
  }
  EXPECT_EQ(FormatUtcIso8601(ParseIso8601Utc("2015-03-18T17:19:59.9996Z"), 3),
            "2015-03-18T17:20:00.000Z");
}

}  // namespace
}  // namespace galio
