// UBX binary messages of the u-blox M8 (protocol versions 15..23.01), decoded from a frame's
// payload. Layouts from the u-blox 8 / M8 receiver description (UBX-13003221), section
// "UBX-NAV": all fields little-endian, offsets in bytes from the start of the payload; checked
// against two independent open-source decoders.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace galio {

constexpr uint8_t kUbxClassNav = 0x01;
constexpr uint8_t kUbxIdNavDop = 0x04;
constexpr uint8_t kUbxIdNavPvt = 0x07;
constexpr uint8_t kUbxIdNavTimeGps = 0x20;
constexpr uint8_t kUbxIdNavSat = 0x35;

// NAV-PVT (0x01 0x07), 92 bytes: the navigation solution of one epoch.
struct UbxNavPvt {
  uint32_t itow_ms = 0;                  // 0: GPS time of week of the epoch [ms]
  int year = 0;                          // 4: U2 UTC
  int month = 0, day = 0;                // 6, 7
  int hour = 0, minute = 0, second = 0;  // 8, 9, 10 (second 0..60)
  uint8_t valid = 0;      // 11: bit 0 validDate, 1 validTime, 2 fullyResolved, 3 validMag
  uint32_t t_acc_ns = 0;  // 12
  int32_t nano_ns = 0;    // 16: fraction of the second, -1e9..1e9 (may be negative)
  uint8_t fix_type = 0;   // 20: 0 none, 1 dead reckoning, 2 2D, 3 3D, 4 GNSS + DR, 5 time only
  uint8_t flags = 0;      // 21: bit 0 gnssFixOK, 1 diffSoln, 6..7 carrSoln (1 float, 2 fixed)
  uint8_t flags2 = 0;     // 22
  int num_sv = 0;         // 23: satellites used
  double longitude_deg = 0, latitude_deg = 0;          // 24, 28: I4 1e-7 deg
  double height_m = 0;                                 // 32: I4 mm, above the ellipsoid
  double height_msl_m = 0;                             // 36: I4 mm, above mean sea level
  double h_acc_m = 0, v_acc_m = 0;                     // 40, 44: U4 mm
  double vel_n_mps = 0, vel_e_mps = 0, vel_d_mps = 0;  // 48, 52, 56: I4 mm/s
  double ground_speed_mps = 0;                         // 60: I4 mm/s
  double heading_motion_deg = 0;                       // 64: I4 1e-5 deg
  double s_acc_mps = 0;                                // 68: U4 mm/s
  double heading_acc_deg = 0;                          // 72: U4 1e-5 deg
  double pdop = 0;                                     // 76: U2 0.01
  uint8_t flags3 = 0;                                  // 78: bit 0 invalidLlh
  double heading_vehicle_deg = 0;                      // 84: I4 1e-5 deg
  double mag_dec_deg = 0, mag_acc_deg = 0;             // 88: I2, 90: U2, 1e-2 deg

  bool valid_date() const { return valid & 0x01; }
  bool valid_time() const { return valid & 0x02; }
  bool gnss_fix_ok() const { return flags & 0x01; }
  bool diff_soln() const { return flags & 0x02; }
  int carr_soln() const { return (flags >> 6) & 0x03; }
};

// NAV-DOP (0x01 0x04), 18 bytes; every DOP U2 scaled 0.01.
struct UbxNavDop {
  uint32_t itow_ms = 0;                                                         // 0
  double gdop = 0, pdop = 0, tdop = 0, vdop = 0, hdop = 0, ndop = 0, edop = 0;  // 4..16
};

// NAV-TIMEGPS (0x01 0x20), 16 bytes: GPS time of the epoch.
struct UbxNavTimeGps {
  uint32_t itow_ms = 0;   // 0
  int32_t ftow_ns = 0;    // 4: fraction, -500000..500000 ns; tow = iTOW / 1e3 + fTOW / 1e9
  int week = 0;           // 8: I2, full week number since 1980-01-06
  int leap_s = 0;         // 10: I1, GPS - UTC [s]
  uint8_t valid = 0;      // 11: bit 0 towValid, 1 weekValid, 2 leapSValid
  uint32_t t_acc_ns = 0;  // 12

  bool tow_valid() const { return valid & 0x01; }
  bool week_valid() const { return valid & 0x02; }
  bool leap_valid() const { return valid & 0x04; }
};

// NAV-SAT (0x01 0x35), 8 + 12 n bytes: every satellite the receiver knows of.
struct UbxNavSatInfo {
  int gnss_id = 0;        // +0: 0 GPS, 1 SBAS, 2 Galileo, 3 BeiDou, 5 QZSS, 6 GLONASS
  int sv_id = 0;          // +1
  int cno_dbhz = 0;       // +2
  int elevation_deg = 0;  // +3: I1, -90..90
  int azimuth_deg = 0;    // +4: I2, 0..360
  double pr_res_m = 0;    // +6: I2 0.1 m, pseudorange residual
  uint32_t flags = 0;     // +8: bits 0..2 qualityInd, 3 svUsed, 4..5 health, 6 diffCorr

  bool used() const { return flags & 0x08; }
  int quality() const { return flags & 0x07; }
};
struct UbxNavSat {
  uint32_t itow_ms = 0;                   // 0
  int version = 0;                        // 4
  std::vector<UbxNavSatInfo> satellites;  // count at 5, blocks from 8
};

using UbxMessage = std::variant<UbxNavPvt, UbxNavDop, UbxNavTimeGps, UbxNavSat>;

enum class UbxParseStatus {
  kOk,
  kUnsupported,  // another class or id (ACK, MON, RXM, ...)
  kMalformed,    // known message with a payload of the wrong length
};

UbxParseStatus ParseUbx(uint8_t ubx_class, uint8_t ubx_id, const std::vector<uint8_t>& payload,
                        UbxMessage* out, std::string* error = nullptr);

// A whole frame: sync, class, id, length, payload, Fletcher checksum (e.g. to poll or configure
// the receiver).
std::vector<uint8_t> EncodeUbxFrame(uint8_t ubx_class, uint8_t ubx_id,
                                    const std::vector<uint8_t>& payload);

}  // namespace galio
