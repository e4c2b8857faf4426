// GNSS log decoding against gpsd: the real NEO-M8N log (shared/data/gnss) decoded by
// drivers/gnss must give the fixes gpsd's regression output (the .chk file's TPV reports)
// gives, field for field, for every epoch both report.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <string>

#include "drivers/gnss/gnss_log_reader.h"
#include "sensor_models/gnss/utc_time.h"

namespace galio {
namespace {

const std::string kLog = std::string(GALIO_SOURCE_DIR) + "/../shared/data/gnss/neo-m8n-nmea.log";

// The value of "key": in one line of gpsd JSON (flat objects of numbers and strings only).
std::optional<std::string> JsonValue(const std::string& line, const std::string& key) {
  const std::string tag = "\"" + key + "\":";
  const size_t at = line.find(tag);
  if (at == std::string::npos) return std::nullopt;
  size_t begin = at + tag.size();
  if (line[begin] == '"') {
    const size_t end = line.find('"', begin + 1);
    return line.substr(begin + 1, end - begin - 1);
  }
  const size_t end = line.find_first_of(",}", begin);
  return line.substr(begin, end - begin);
}

struct GpsdTpv {
  int mode = 0;
  std::optional<std::string> time;
  double lat = 0, lon = 0;
  std::optional<double> alt_msl, alt_hae;
};

std::vector<GpsdTpv> ReadTpv(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::vector<GpsdTpv> out;
  for (std::string line; std::getline(in, line);) {
    if (line.find("\"class\":\"TPV\"") == std::string::npos) continue;
    GpsdTpv t;
    t.mode = std::stoi(JsonValue(line, "mode").value_or("0"));
    t.time = JsonValue(line, "time");
    t.lat = std::stod(JsonValue(line, "lat").value_or("nan"));
    t.lon = std::stod(JsonValue(line, "lon").value_or("nan"));
    if (auto v = JsonValue(line, "altMSL")) t.alt_msl = std::stod(*v);
    if (auto v = JsonValue(line, "altHAE")) t.alt_hae = std::stod(*v);
    out.push_back(t);
  }
  return out;
}

TEST(GnssGpsd, RealLogAgreesWithGpsdForEveryFix) {
  const GnssLog log = DecodeGnssLog(kLog);
  const std::vector<GpsdTpv> tpv = ReadTpv(kLog + ".chk");
  ASSERT_GT(tpv.size(), 20u);

  // Our fixes by UTC time of day in milliseconds.
  std::map<long long, GnssFix> by_time;
  for (const GnssFix& f : log.fixes) by_time[std::llround(std::fmod(f.utc, 86400.0) * 1e3)] = f;

  // gpsd dates this 2015 log 1024 GPS weeks later (2034-11-01 for 2015-03-18): its regression
  // run guesses the GPS week rollover from its build date. Time of day must agree exactly and
  // the dates by exactly that many weeks.
  constexpr double kRollover = 1024 * 604800.0;
  int matched = 0, timed = 0;
  for (const GpsdTpv& t : tpv) {
    if (!t.time) continue;  // gpsd's first report, from a GLL before any date: we have no UTC
    ++timed;
    const double gpsd_utc = ParseIso8601Utc(*t.time);
    const auto it = by_time.find(std::llround(std::fmod(gpsd_utc, 86400.0) * 1e3));
    ASSERT_NE(it, by_time.end()) << "no fix of ours at " << *t.time;
    const GnssFix& f = it->second;
    EXPECT_NEAR(gpsd_utc - f.utc, kRollover, 1e-6) << *t.time;
    EXPECT_EQ(f.mode, t.mode) << *t.time;
    EXPECT_NEAR(f.latitude, t.lat, 1e-7) << *t.time;
    EXPECT_NEAR(f.longitude, t.lon, 1e-7) << *t.time;
    ASSERT_TRUE(t.alt_msl && t.alt_hae) << *t.time;
    EXPECT_NEAR(f.altitude_msl, *t.alt_msl, 1e-3) << *t.time;
    EXPECT_NEAR(f.altitude_msl + f.geoid_separation, *t.alt_hae, 1e-3) << *t.time;
    ++matched;
  }
  std::printf("gpsd agreement: %d of %d timed TPV reports matched (%zu fixes decoded)\n", matched,
              timed, log.fixes.size());
  EXPECT_EQ(matched, timed);
  EXPECT_GE(matched, 20);
  // gpsd reports an epoch when the next begins, so the log's last epoch has no TPV; the GLL
  // at the start, before any RMC date, is the one epoch we cannot date.
  EXPECT_EQ(log.fixes.size(), static_cast<size_t>(matched) + 1);
  EXPECT_EQ(log.counters.assembly.epochs_without_date, 1u);
  EXPECT_EQ(log.counters.nmea_malformed, 0u);
  EXPECT_EQ(log.counters.framer.nmea_bad_checksum, 0u);
}

// The real log's satellite count: GGA caps it at 12, the two GSA sentences list 9 GPS and 5
// GLONASS satellites, and gpsd counts 14 used (its SKY uSat).
TEST(GnssGpsd, SatellitesUsedComeFromGsa) {
  const GnssLog log = DecodeGnssLog(kLog);
  ASSERT_FALSE(log.fixes.empty());
  EXPECT_EQ(log.fixes.front().satellites, 14);
  EXPECT_NEAR(log.fixes.front().hdop, 0.91, 1e-12);
  EXPECT_NEAR(log.fixes.front().vdop, 1.27, 1e-12);
  EXPECT_EQ(log.fixes.front().quality, 1);
  // 0.117 knots.
  EXPECT_NEAR(log.fixes.front().speed_mps, 0.117 * 1852 / 3600, 1e-12);
  EXPECT_TRUE(std::isnan(log.fixes.front().course_deg));
}

}  // namespace
}  // namespace galio
