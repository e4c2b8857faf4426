#include "drivers/gnss/ubx_messages.h"

namespace galio {
namespace {

// Little-endian reads at a byte offset; callers check the payload length first.
class Reader {
 public:
  explicit Reader(const std::vector<uint8_t>& p) : p_(p) {}
  uint8_t U1(size_t at) const { return p_[at]; }
  int8_t I1(size_t at) const { return static_cast<int8_t>(p_[at]); }
  uint16_t U2(size_t at) const { return static_cast<uint16_t>(p_[at] | (p_[at + 1] << 8)); }
  int16_t I2(size_t at) const { return static_cast<int16_t>(U2(at)); }
  uint32_t U4(size_t at) const {
    return static_cast<uint32_t>(p_[at]) | (static_cast<uint32_t>(p_[at + 1]) << 8) |
           (static_cast<uint32_t>(p_[at + 2]) << 16) | (static_cast<uint32_t>(p_[at + 3]) << 24);
  }
  int32_t I4(size_t at) const { return static_cast<int32_t>(U4(at)); }

 private:
  const std::vector<uint8_t>& p_;
};

UbxNavPvt ParsePvt(const Reader& r) {
  UbxNavPvt m;
  m.itow_ms = r.U4(0);
  m.year = r.U2(4);
  m.month = r.U1(6);
  m.day = r.U1(7);
  m.hour = r.U1(8);
  m.minute = r.U1(9);
  m.second = r.U1(10);
  m.valid = r.U1(11);
  m.t_acc_ns = r.U4(12);
  m.nano_ns = r.I4(16);
  m.fix_type = r.U1(20);
  m.flags = r.U1(21);
  m.flags2 = r.U1(22);
  m.num_sv = r.U1(23);
  m.longitude_deg = r.I4(24) * 1e-7;
  m.latitude_deg = r.I4(28) * 1e-7;
  m.height_m = r.I4(32) * 1e-3;
  m.height_msl_m = r.I4(36) * 1e-3;
  m.h_acc_m = r.U4(40) * 1e-3;
  m.v_acc_m = r.U4(44) * 1e-3;
  m.vel_n_mps = r.I4(48) * 1e-3;
  m.vel_e_mps = r.I4(52) * 1e-3;
  m.vel_d_mps = r.I4(56) * 1e-3;
  m.ground_speed_mps = r.I4(60) * 1e-3;
  m.heading_motion_deg = r.I4(64) * 1e-5;
  m.s_acc_mps = r.U4(68) * 1e-3;
  m.heading_acc_deg = r.U4(72) * 1e-5;
  m.pdop = r.U2(76) * 0.01;
  m.flags3 = r.U1(78);
  m.heading_vehicle_deg = r.I4(84) * 1e-5;
  m.mag_dec_deg = r.I2(88) * 1e-2;
  m.mag_acc_deg = r.U2(90) * 1e-2;
  return m;
}

UbxNavDop ParseDop(const Reader& r) {
  UbxNavDop m;
  m.itow_ms = r.U4(0);
  m.gdop = r.U2(4) * 0.01;
  m.pdop = r.U2(6) * 0.01;
  m.tdop = r.U2(8) * 0.01;
  m.vdop = r.U2(10) * 0.01;
  m.hdop = r.U2(12) * 0.01;
  m.ndop = r.U2(14) * 0.01;
  m.edop = r.U2(16) * 0.01;
  return m;
}

UbxNavTimeGps ParseTimeGps(const Reader& r) {
  UbxNavTimeGps m;
  m.itow_ms = r.U4(0);
  m.ftow_ns = r.I4(4);
  m.week = r.I2(8);
  m.leap_s = r.I1(10);
  m.valid = r.U1(11);
  m.t_acc_ns = r.U4(12);
  return m;
}

UbxNavSat ParseSat(const Reader& r, size_t count) {
  UbxNavSat m;
  m.itow_ms = r.U4(0);
  m.version = r.U1(4);
  for (size_t k = 0; k < count; ++k) {
    const size_t at = 8 + 12 * k;
    UbxNavSatInfo s;
    s.gnss_id = r.U1(at);
    s.sv_id = r.U1(at + 1);
    s.cno_dbhz = r.U1(at + 2);
    s.elevation_deg = r.I1(at + 3);
    s.azimuth_deg = r.I2(at + 4);
    s.pr_res_m = r.I2(at + 6) * 0.1;
    s.flags = r.U4(at + 8);
    m.satellites.push_back(s);
  }
  return m;
}

}  // namespace

UbxParseStatus ParseUbx(uint8_t ubx_class, uint8_t ubx_id, const std::vector<uint8_t>& payload,
                        UbxMessage* out, std::string* error) {
  if (ubx_class != kUbxClassNav) return UbxParseStatus::kUnsupported;
  const auto expect = [&](const char* name, size_t n) {
    if (payload.size() == n) return true;
    if (error) {
      *error = std::string(name) + " payload of " + std::to_string(payload.size()) +
               " bytes, expected " + std::to_string(n);
    }
    return false;
  };
  const Reader r(payload);
  switch (ubx_id) {
    case kUbxIdNavPvt:
      if (!expect("NAV-PVT", 92)) return UbxParseStatus::kMalformed;
      *out = ParsePvt(r);
      return UbxParseStatus::kOk;
    case kUbxIdNavDop:
      if (!expect("NAV-DOP", 18)) return UbxParseStatus::kMalformed;
      *out = ParseDop(r);
      return UbxParseStatus::kOk;
    case kUbxIdNavTimeGps:
      if (!expect("NAV-TIMEGPS", 16)) return UbxParseStatus::kMalformed;
      *out = ParseTimeGps(r);
      return UbxParseStatus::kOk;
    case kUbxIdNavSat: {
      const size_t count = payload.size() >= 8 ? payload[5] : 0;
      if (!expect("NAV-SAT", 8 + 12 * count)) return UbxParseStatus::kMalformed;
      *out = ParseSat(r, count);
      return UbxParseStatus::kOk;
    }
    default:
      return UbxParseStatus::kUnsupported;
  }
}

std::vector<uint8_t> EncodeUbxFrame(uint8_t ubx_class, uint8_t ubx_id,
                                    const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> frame;
  frame.reserve(payload.size() + 8);
  for (uint8_t b :
       {uint8_t{0xB5}, uint8_t{0x62}, ubx_class, ubx_id,
        static_cast<uint8_t>(payload.size() & 0xFF), static_cast<uint8_t>(payload.size() >> 8)}) {
    frame.push_back(b);
  }
  for (uint8_t b : payload) frame.push_back(b);
  uint8_t ck_a = 0, ck_b = 0;
  for (size_t i = 2; i < frame.size(); ++i) {
    ck_a = static_cast<uint8_t>(ck_a + frame[i]);
    ck_b = static_cast<uint8_t>(ck_b + ck_a);
  }
  frame.push_back(ck_a);
  frame.push_back(ck_b);
  return frame;
}

}  // namespace galio
