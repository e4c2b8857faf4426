// UBX decoding: a NAV-PVT frame assembled here byte by byte, in the order of the u-blox M8
// protocol description's table, decodes to the values put in; NAV-DOP, NAV-TIMEGPS and NAV-SAT
// likewise; epochs are grouped by iTOW; a stream carrying both NMEA and UBX reports each
// epoch once.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/gnss/gnss_stream_decoder.h"
#include "drivers/gnss/ubx_messages.h"
#include "sensor_models/gnss/utc_time.h"

namespace galio {
namespace {

// Appends little-endian fields one after another, as the protocol table lists them.
class Bytes {
 public:
  Bytes& U1(uint8_t v) {
    b_.push_back(v);
    return *this;
  }
  Bytes& U2(uint16_t v) { return U1(v & 0xFF).U1(v >> 8); }
  Bytes& U4(uint32_t v) { return U2(v & 0xFFFF).U2(v >> 16); }
  Bytes& I1(int8_t v) { return U1(static_cast<uint8_t>(v)); }
  Bytes& I2(int16_t v) { return U2(static_cast<uint16_t>(v)); }
  Bytes& I4(int32_t v) { return U4(static_cast<uint32_t>(v)); }
  size_t size() const { return b_.size(); }
  const std::vector<uint8_t>& bytes() const { return b_; }

 private:
  std::vector<uint8_t> b_;
};

// Sync, class, id, length, payload, then CK_A / CK_B (Fletcher-8 over class..payload).
std::vector<uint8_t> Frame(uint8_t cls, uint8_t id, const std::vector<uint8_t>& payload) {
  Bytes f;
  f.U1(0xB5).U1(0x62).U1(cls).U1(id).U2(static_cast<uint16_t>(payload.size()));
  for (uint8_t b : payload) f.U1(b);
  uint8_t a = 0, b = 0;
  for (size_t i = 2; i < f.size(); ++i) {
    a = static_cast<uint8_t>(a + f.bytes()[i]);
    b = static_cast<uint8_t>(b + a);
  }
  return f.U1(a).U1(b).bytes();
}

constexpr uint32_t kItow = 345600500;

// 2024-02-29 23:59:58 minus 0.123456789 s (nano is signed), 3D fix at 44.0690105 N,
// 121.3142463 W, 1147.2 m MSL, 1125.9 m ellipsoidal.
std::vector<uint8_t> PvtPayload(uint32_t itow = kItow, uint8_t valid = 0x07, uint8_t fix_type = 3,
                                uint8_t flags = 0x01) {
  Bytes p;
  p.U4(itow);               // 0 iTOW [ms]
  p.U2(2024).U1(2).U1(29);  // 4 year, 6 month, 7 day
  p.U1(23).U1(59).U1(58);   // 8 hour, 9 min, 10 sec
  p.U1(valid);              // 11 valid
  p.U4(25);                 // 12 tAcc [ns]
  p.I4(-123456789);         // 16 nano [ns]
  EXPECT_EQ(p.size(), 20u);
  p.U1(fix_type).U1(flags).U1(0);   // 20 fixType, 21 flags, 22 flags2
  p.U1(17);                         // 23 numSV
  p.I4(-1213142463).I4(440690105);  // 24 lon, 28 lat [1e-7 deg]
  p.I4(1125900).I4(1147200);        // 32 height, 36 hMSL [mm]
  EXPECT_EQ(p.size(), 40u);
  p.U4(1500).U4(2500);           // 40 hAcc, 44 vAcc [mm]
  p.I4(1000).I4(-2000).I4(300);  // 48 velN, 52 velE, 56 velD [mm/s]
  p.I4(2236);                    // 60 gSpeed [mm/s]
  p.I4(29656505);                // 64 headMot [1e-5 deg]
  p.U4(100).U4(500000);          // 68 sAcc [mm/s], 72 headAcc [1e-5 deg]
  EXPECT_EQ(p.size(), 76u);
  p.U2(156);                            // 76 pDOP [0.01]
  p.U1(0);                              // 78 flags3
  for (int i = 0; i < 5; ++i) p.U1(0);  // 79 reserved
  p.I4(-500000);                        // 84 headVeh [1e-5 deg]
  p.I2(1440).U2(50);                    // 88 magDec, 90 magAcc [1e-2 deg]
  EXPECT_EQ(p.size(), 92u);
  return p.bytes();
}

std::vector<uint8_t> DopPayload(uint32_t itow = kItow) {
  Bytes p;
  p.U4(itow).U2(168).U2(156).U2(81).U2(127).U2(91).U2(73).U2(42);  // g p t v h n e DOP
  return p.bytes();
}

std::vector<uint8_t> TimeGpsPayload(uint32_t itow, int32_t ftow, int16_t week, int8_t leap,
                                    uint8_t valid) {
  Bytes p;
  p.U4(itow).I4(ftow).I2(week).I1(leap).U1(valid).U4(30);
  return p.bytes();
}

struct Decoded {
  std::vector<GnssFix> fixes;
  GnssDecodeCounters counters;
};

Decoded Decode(const std::vector<std::vector<uint8_t>>& frames, double start = 0,
               size_t chunk = 5) {
  std::vector<uint8_t> stream;
  for (const auto& f : frames) stream.insert(stream.end(), f.begin(), f.end());
  GnssStreamDecoder decoder(start);
  Decoded d;
  for (size_t at = 0; at < stream.size(); at += chunk) {
    decoder.Feed(stream.data() + at, std::min(chunk, stream.size() - at), &d.fixes);
  }
  decoder.Finish(&d.fixes);
  d.counters = decoder.counters();
  return d;
}

TEST(GnssUbx, NavPvtFieldsDecode) {
  UbxMessage m;
  ASSERT_EQ(ParseUbx(0x01, 0x07, PvtPayload(), &m), UbxParseStatus::kOk);
  const UbxNavPvt& p = std::get<UbxNavPvt>(m);
  EXPECT_EQ(p.itow_ms, kItow);
  EXPECT_EQ(p.year, 2024);
  EXPECT_EQ(p.month, 2);
  EXPECT_EQ(p.day, 29);
  EXPECT_EQ(p.hour, 23);
  EXPECT_EQ(p.minute, 59);
  EXPECT_EQ(p.second, 58);
  EXPECT_EQ(p.nano_ns, -123456789);
  EXPECT_EQ(p.t_acc_ns, 25u);
  EXPECT_EQ(p.fix_type, 3);
  EXPECT_TRUE(p.gnss_fix_ok());
  EXPECT_EQ(p.num_sv, 17);
  EXPECT_DOUBLE_EQ(p.longitude_deg, -121.3142463);
  EXPECT_DOUBLE_EQ(p.latitude_deg, 44.0690105);
  EXPECT_DOUBLE_EQ(p.height_m, 1125.9);
  EXPECT_DOUBLE_EQ(p.height_msl_m, 1147.2);
  EXPECT_DOUBLE_EQ(p.h_acc_m, 1.5);
  EXPECT_DOUBLE_EQ(p.v_acc_m, 2.5);
  EXPECT_DOUBLE_EQ(p.vel_n_mps, 1.0);
  EXPECT_DOUBLE_EQ(p.vel_e_mps, -2.0);
  EXPECT_DOUBLE_EQ(p.vel_d_mps, 0.3);
  EXPECT_DOUBLE_EQ(p.ground_speed_mps, 2.236);
  EXPECT_DOUBLE_EQ(p.heading_motion_deg, 296.56505);
  EXPECT_DOUBLE_EQ(p.s_acc_mps, 0.1);
  EXPECT_DOUBLE_EQ(p.heading_acc_deg, 5.0);
  EXPECT_DOUBLE_EQ(p.pdop, 1.56);
  EXPECT_DOUBLE_EQ(p.heading_vehicle_deg, -5.0);
  EXPECT_DOUBLE_EQ(p.mag_dec_deg, 14.4);
  EXPECT_DOUBLE_EQ(p.mag_acc_deg, 0.5);
}

TEST(GnssUbx, NavPvtFrameBuiltByteByByteGivesTheFix) {
  const double start = ParseIso8601Utc("2024-02-29T23:00:00Z");
  const Decoded d =
      Decode({Frame(0x01, 0x07, PvtPayload()), Frame(0x01, 0x04, DopPayload())}, start, 1);
  ASSERT_EQ(d.fixes.size(), 1u);
  const GnssFix& f = d.fixes[0];
  const double utc = ParseIso8601Utc("2024-02-29T23:59:57.876543211Z");
  EXPECT_NEAR(f.utc, utc, 1e-6);
  EXPECT_NEAR(f.t, utc - start, 1e-6);
  EXPECT_NEAR(f.latitude, 44.0690105, 1e-12);
  EXPECT_NEAR(f.longitude, -121.3142463, 1e-12);
  EXPECT_NEAR(f.altitude_msl, 1147.2, 1e-9);
  EXPECT_NEAR(f.geoid_separation, -21.3, 1e-9);
  EXPECT_EQ(f.mode, 3);
  EXPECT_EQ(f.quality, 1);
  EXPECT_EQ(f.satellites, 17);
  EXPECT_NEAR(f.hdop, 0.91, 1e-12);  // from NAV-DOP of the same iTOW
  EXPECT_NEAR(f.vdop, 1.27, 1e-12);
  EXPECT_NEAR(f.speed_mps, 2.236, 1e-12);
  EXPECT_NEAR(f.course_deg, 296.56505, 1e-9);
  EXPECT_EQ(d.counters.ubx_parsed, 2u);
  EXPECT_EQ(d.counters.framer.skipped(), 0u);
}

TEST(GnssUbx, FixTypesAndFlags) {
  // 2D; differential; no fix (gnssFixOK clear); time-only.
  const Decoded d = Decode({Frame(0x01, 0x07, PvtPayload(1000, 0x07, 2, 0x01)),
                            Frame(0x01, 0x07, PvtPayload(2000, 0x07, 3, 0x03)),
                            Frame(0x01, 0x07, PvtPayload(3000, 0x07, 3, 0x00)),
                            Frame(0x01, 0x07, PvtPayload(4000, 0x07, 5, 0x01))});
  // One UTC in all four payloads: the later three are dropped as duplicates of the first...
  EXPECT_EQ(d.fixes.size(), 1u);
  EXPECT_EQ(d.counters.assembly.duplicate_epochs, 3u);
  // ...so look at each epoch's fix directly.
  const auto fix_of = [](uint8_t type, uint8_t flags) {
    UbxMessage m;
    ParseUbx(0x01, 0x07, PvtPayload(1, 0x07, type, flags), &m);
    return UbxEpochFix(std::get<UbxNavPvt>(m), std::nullopt);
  };
  EXPECT_EQ(fix_of(2, 0x01).mode, 2);
  EXPECT_EQ(fix_of(2, 0x01).quality, 1);
  EXPECT_EQ(fix_of(3, 0x03).quality, 2);  // diffSoln
  EXPECT_EQ(fix_of(3, 0x81).quality, 4);  // carrSoln fixed
  EXPECT_EQ(fix_of(3, 0x41).quality, 5);  // carrSoln float
  EXPECT_EQ(fix_of(3, 0x00).mode, 0);     // gnssFixOK clear
  EXPECT_EQ(fix_of(3, 0x00).quality, 0);
  EXPECT_EQ(fix_of(5, 0x01).mode, 0);     // time only
  EXPECT_EQ(fix_of(1, 0x01).mode, 0);     // dead reckoning only
  EXPECT_EQ(fix_of(4, 0x01).mode, 3);     // GNSS + dead reckoning
  EXPECT_EQ(fix_of(3, 0x00).hdop, 99.0);  // no NAV-DOP: unknown
}

TEST(GnssUbx, TimeFromNavTimeGpsWhenPvtHasNone) {
  // Week 2303, TOW 345600.5 s is GPS 2024-02-29T00:00:00.5, UTC 18 s earlier.
  const uint32_t itow = 345600500;
  const Decoded d = Decode({Frame(0x01, 0x20, TimeGpsPayload(itow, 0, 2303, 18, 0x07)),
                            Frame(0x01, 0x07, PvtPayload(itow, 0x00))});
  ASSERT_EQ(d.fixes.size(), 1u);
  EXPECT_NEAR(d.fixes[0].utc, ParseIso8601Utc("2024-02-28T23:59:42.5Z"), 1e-6);

  UbxMessage m;
  ASSERT_EQ(ParseUbx(0x01, 0x20, TimeGpsPayload(itow, -250000, 2303, 18, 0x07), &m),
            UbxParseStatus::kOk);
  const UbxNavTimeGps& t = std::get<UbxNavTimeGps>(m);
  EXPECT_EQ(t.itow_ms, itow);
  EXPECT_EQ(t.ftow_ns, -250000);
  EXPECT_EQ(t.week, 2303);
  EXPECT_EQ(t.leap_s, 18);
  EXPECT_TRUE(t.tow_valid() && t.week_valid() && t.leap_valid());
  EXPECT_EQ(t.t_acc_ns, 30u);

  // Leap seconds not yet known (leapSValid clear) and no valid PVT time: no UTC, counted.
  const Decoded none = Decode({Frame(0x01, 0x20, TimeGpsPayload(itow, 0, 2303, 18, 0x03)),
                               Frame(0x01, 0x07, PvtPayload(itow, 0x00))});
  EXPECT_TRUE(none.fixes.empty());
  EXPECT_EQ(none.counters.assembly.epochs_without_time, 1u);
}

TEST(GnssUbx, NavSatAndNavDopDecode) {
  Bytes sat;
  sat.U4(kItow).U1(1).U1(2).U1(0).U1(0);                          // iTOW, version, numSvs
  sat.U1(0).U1(12).U1(42).I1(35).I2(271).I2(-15).U4(0x0000190F);  // GPS 12, used
  sat.U1(6).U1(3).U1(0).I1(-5).I2(3).I2(0).U4(0x00000001);        // GLONASS 3, not used
  UbxMessage m;
  ASSERT_EQ(ParseUbx(0x01, 0x35, sat.bytes(), &m), UbxParseStatus::kOk);
  const UbxNavSat& s = std::get<UbxNavSat>(m);
  EXPECT_EQ(s.itow_ms, kItow);
  EXPECT_EQ(s.version, 1);
  ASSERT_EQ(s.satellites.size(), 2u);
  EXPECT_EQ(s.satellites[0].gnss_id, 0);
  EXPECT_EQ(s.satellites[0].sv_id, 12);
  EXPECT_EQ(s.satellites[0].cno_dbhz, 42);
  EXPECT_EQ(s.satellites[0].elevation_deg, 35);
  EXPECT_EQ(s.satellites[0].azimuth_deg, 271);
  EXPECT_DOUBLE_EQ(s.satellites[0].pr_res_m, -1.5);
  EXPECT_TRUE(s.satellites[0].used());
  EXPECT_EQ(s.satellites[0].quality(), 7);
  EXPECT_EQ(s.satellites[1].gnss_id, 6);
  EXPECT_EQ(s.satellites[1].elevation_deg, -5);
  EXPECT_FALSE(s.satellites[1].used());

  // A count that does not match the length, a NAV-PVT one byte short: malformed.
  std::vector<uint8_t> wrong = sat.bytes();
  wrong[5] = 3;
  EXPECT_EQ(ParseUbx(0x01, 0x35, wrong, &m), UbxParseStatus::kMalformed);
  std::vector<uint8_t> short_pvt = PvtPayload();
  short_pvt.pop_back();
  std::string error;
  EXPECT_EQ(ParseUbx(0x01, 0x07, short_pvt, &m, &error), UbxParseStatus::kMalformed);
  EXPECT_NE(error.find("NAV-PVT"), std::string::npos) << error;
  EXPECT_EQ(ParseUbx(0x05, 0x01, {0x06, 0x01}, &m), UbxParseStatus::kUnsupported);  // ACK-ACK

  ASSERT_EQ(ParseUbx(0x01, 0x04, DopPayload(), &m), UbxParseStatus::kOk);
  const UbxNavDop& dop = std::get<UbxNavDop>(m);
  EXPECT_DOUBLE_EQ(dop.gdop, 1.68);
  EXPECT_DOUBLE_EQ(dop.pdop, 1.56);
  EXPECT_DOUBLE_EQ(dop.tdop, 0.81);
  EXPECT_DOUBLE_EQ(dop.vdop, 1.27);
  EXPECT_DOUBLE_EQ(dop.hdop, 0.91);
  EXPECT_DOUBLE_EQ(dop.ndop, 0.73);
  EXPECT_DOUBLE_EQ(dop.edop, 0.42);
}

TEST(GnssUbx, EncodeUbxFrameMatchesTheHandBuiltFrame) {
  const std::vector<uint8_t> payload = PvtPayload();
  EXPECT_EQ(EncodeUbxFrame(0x01, 0x07, payload), Frame(0x01, 0x07, payload));
  // The poll of MON-VER as u-blox documents it: B5 62 0A 04 00 00 0E 34.
  EXPECT_EQ(EncodeUbxFrame(0x0A, 0x04, {}),
            (std::vector<uint8_t>{0xB5, 0x62, 0x0A, 0x04, 0x00, 0x00, 0x0E, 0x34}));
}

TEST(GnssUbx, NmeaBesideUbxGivesEachEpochOnce) {
  // A receiver with both protocols on: NMEA and UBX for three epochs, UTC 23:59:57, 58, 59.
  const auto nmea = [](const std::string& body) {
    uint8_t x = 0;
    for (char c : body) x ^= static_cast<uint8_t>(c);
    char ck[3];
    std::snprintf(ck, sizeof(ck), "%02X", x);
    const std::string s = "$" + body + "*" + ck + "\r\n";
    return std::vector<uint8_t>(s.begin(), s.end());
  };
  const auto pvt = [](uint32_t itow, uint8_t second) {
    std::vector<uint8_t> p = PvtPayload(itow);
    p[10] = second;
    p[16] = p[17] = p[18] = p[19] = 0;  // nano 0
    return Frame(0x01, 0x07, p);
  };
  std::vector<std::vector<uint8_t>> stream;
  for (int k = 0; k < 3; ++k) {
    const std::string hhmmss = "2359" + std::to_string(57 + k) + ".00";
    stream.push_back(nmea("GNRMC," + hhmmss + ",A,4404.14063,N,12118.85478,W,0.117,,290224,,,A"));
    stream.push_back(
        nmea("GNGGA," + hhmmss + ",4404.14063,N,12118.85478,W,1,12,0.91,1147.2,M,-21.3,M,,"));
    stream.push_back(pvt(1000 * (k + 1), static_cast<uint8_t>(57 + k)));
  }
  const Decoded d = Decode(stream);
  // Once NAV-PVT is seen the fixes come from UBX alone (1e-7 deg, not NMEA's 1e-5 minutes):
  // the NMEA epochs, each closed by the next one after a NAV-PVT, are dropped.
  ASSERT_EQ(d.fixes.size(), 3u);
  const double day = ParseIso8601Utc("2024-02-29T00:00:00Z");
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(d.fixes[k].utc - day, 86397.0 + k, 1e-6);
    EXPECT_NEAR(d.fixes[k].latitude, 44.0690105, 1e-12);
    EXPECT_EQ(d.fixes[k].satellites, 17);  // NAV-PVT's, not GGA's 12
  }
  EXPECT_EQ(d.counters.assembly.duplicate_epochs, 3u);
}

}  // namespace
}  // namespace galio
