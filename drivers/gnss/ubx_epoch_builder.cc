#include "drivers/gnss/ubx_epoch_builder.h"

#include "drivers/gnss/utc_clock.h"

namespace galio {
namespace {

uint32_t ItowOf(const UbxMessage& m) {
  return std::visit([](const auto& msg) { return msg.itow_ms; }, m);
}

}  // namespace

std::optional<double> UbxEpochUtc(const UbxNavPvt& pvt, const std::optional<UbxNavTimeGps>& tg) {
  if (pvt.valid_date() && pvt.valid_time()) {
    const std::optional<double> midnight =
        UtcToUnixSeconds(UtcDate{pvt.year, pvt.month, pvt.day}, 0.0);
    if (midnight && pvt.hour < 24 && pvt.minute < 60 && pvt.second <= 60) {
      // nano is signed: the rounded second may lie after the true instant.
      return *midnight + pvt.hour * 3600.0 + pvt.minute * 60.0 + pvt.second + pvt.nano_ns * 1e-9;
    }
  }
  if (tg && tg->tow_valid() && tg->week_valid() && tg->leap_valid()) {
    return kGpsEpochUnixSeconds + tg->week * kSecondsPerGpsWeek + tg->itow_ms * 1e-3 +
           tg->ftow_ns * 1e-9 - tg->leap_s;
  }
  return std::nullopt;
}

GnssFix UbxEpochFix(const UbxNavPvt& pvt, const std::optional<UbxNavDop>& dop) {
  GnssFix fix;
  fix.satellites = pvt.num_sv;
  if (dop) {
    fix.hdop = dop->hdop;
    fix.vdop = dop->vdop;
  }
  // fixType 1 (dead reckoning only) and 5 (time only) carry no GNSS position; the NEO-M8N
  // has no dead reckoning. invalidLlh (flags3 bit 0) marks a position not to be used.
  const bool position = pvt.gnss_fix_ok() && !(pvt.flags3 & 0x01) &&
                        (pvt.fix_type == 2 || pvt.fix_type == 3 || pvt.fix_type == 4);
  if (!position) return fix;
  fix.latitude = pvt.latitude_deg;
  fix.longitude = pvt.longitude_deg;
  fix.altitude_msl = pvt.height_msl_m;
  fix.geoid_separation = pvt.height_m - pvt.height_msl_m;
  fix.mode = pvt.fix_type == 2 ? 2 : 3;
  // As the receiver maps it to GGA: RTK fixed 4, float 5, differential 2, else 1.
  fix.quality = pvt.carr_soln() == 2 ? 4 : pvt.carr_soln() == 1 ? 5 : pvt.diff_soln() ? 2 : 1;
  fix.speed_mps = pvt.ground_speed_mps;
  fix.course_deg = pvt.heading_motion_deg;
  return fix;
}

void UbxEpochBuilder::Add(const UbxMessage& message, std::vector<GnssFix>* out) {
  const uint32_t itow = ItowOf(message);
  if (itow_ms_ && *itow_ms_ != itow) Close(out);
  itow_ms_ = itow;
  if (const auto* p = std::get_if<UbxNavPvt>(&message)) pvt_ = *p;
  if (const auto* d = std::get_if<UbxNavDop>(&message)) dop_ = *d;
  if (const auto* t = std::get_if<UbxNavTimeGps>(&message)) time_gps_ = *t;
}

void UbxEpochBuilder::Finish(std::vector<GnssFix>* out) { Close(out); }

void UbxEpochBuilder::Close(std::vector<GnssFix>* out) {
  const std::optional<UbxNavPvt> pvt = pvt_;
  const std::optional<UbxNavDop> dop = dop_;
  const std::optional<UbxNavTimeGps> time_gps = time_gps_;
  itow_ms_.reset();
  pvt_.reset();
  dop_.reset();
  time_gps_.reset();
  if (!pvt) return;  // NAV-SAT or NAV-DOP alone make no fix
  const std::optional<double> utc = UbxEpochUtc(*pvt, time_gps);
  if (!utc) {
    ++epochs_without_time_;
    return;
  }
  GnssFix fix = UbxEpochFix(*pvt, dop);
  fix.utc = *utc;
  out->push_back(fix);
}

}  // namespace galio
