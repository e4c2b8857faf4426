#include "drivers/gnss/nmea_epoch_builder.h"

#include <algorithm>
#include <cmath>

namespace galio {
namespace {

constexpr double kMpsPerKnot = 1852.0 / 3600.0;
// Two time stamps closer than this belong to one epoch (receivers print centiseconds).
constexpr double kSameEpochS = 1e-3;

std::optional<double> TimeOf(const NmeaMessage& m) {
  if (const auto* g = std::get_if<NmeaGga>(&m)) return g->time_of_day;
  if (const auto* r = std::get_if<NmeaRmc>(&m)) return r->time_of_day;
  if (const auto* l = std::get_if<NmeaGll>(&m)) return l->time_of_day;
  return std::nullopt;
}

// RMC / GLL / VTG mode indicator as a GGA quality.
int QualityOfMode(char mode) {
  switch (mode) {
    case 'D':
      return 2;
    case 'R':
      return 4;
    case 'F':
      return 5;
    case 'E':
      return 6;
    case 'N':
      return 0;
    default:
      return 1;  // A autonomous, or a receiver older than NMEA 2.3
  }
}

}  // namespace

GnssFix NmeaEpochFix(const std::optional<NmeaGga>& gga, const std::optional<NmeaRmc>& rmc,
                     const std::optional<NmeaGll>& gll, const std::optional<NmeaVtg>& vtg,
                     const std::vector<NmeaGsa>& gsa) {
  GnssFix fix;
  bool has_altitude = false;
  if (gga && gga->position && gga->quality > 0) {
    fix.latitude = gga->position->latitude;
    fix.longitude = gga->position->longitude;
    fix.quality = gga->quality;
    if (gga->altitude_msl) {
      has_altitude = true;
      fix.altitude_msl = *gga->altitude_msl;
    }
    fix.geoid_separation = gga->geoid_separation.value_or(0.0);
  } else if (rmc && rmc->active && rmc->position && QualityOfMode(rmc->mode) > 0) {
    fix.latitude = rmc->position->latitude;
    fix.longitude = rmc->position->longitude;
    fix.quality = QualityOfMode(rmc->mode);
  } else if (gll && gll->active && gll->position && QualityOfMode(gll->mode) > 0) {
    fix.latitude = gll->position->latitude;
    fix.longitude = gll->position->longitude;
    fix.quality = QualityOfMode(gll->mode);
  }

  size_t used = 0;
  int gsa_mode = 0;
  std::optional<double> gsa_hdop, gsa_vdop;  // every system's GSA carries the same DOPs
  for (const NmeaGsa& s : gsa) {
    used += s.used_ids.size();
    gsa_mode = std::max(gsa_mode, s.fix_mode);
    if (!gsa_hdop) gsa_hdop = s.hdop;
    if (!gsa_vdop) gsa_vdop = s.vdop;
  }
  fix.hdop = gga && gga->hdop ? *gga->hdop : gsa_hdop.value_or(fix.hdop);
  fix.vdop = gsa_vdop.value_or(fix.vdop);
  fix.satellites = std::max(static_cast<int>(used), gga && gga->satellites ? *gga->satellites : 0);

  if (fix.quality > 0) {
    // GSA says 2D or 3D; without it (or when it contradicts the position) the altitude does.
    fix.mode = gsa_mode >= 2 ? gsa_mode : (has_altitude ? 3 : 2);
    if (rmc && rmc->speed_knots) {
      fix.speed_mps = *rmc->speed_knots * kMpsPerKnot;
    } else if (vtg && vtg->speed_knots) {
      fix.speed_mps = *vtg->speed_knots * kMpsPerKnot;
    } else if (vtg && vtg->speed_kmh) {
      fix.speed_mps = *vtg->speed_kmh / 3.6;
    }
    if (rmc && rmc->course_deg) {
      fix.course_deg = *rmc->course_deg;
    } else if (vtg && vtg->course_true_deg) {
      fix.course_deg = *vtg->course_true_deg;
    }
  }
  return fix;
}

void NmeaEpochBuilder::Add(const NmeaMessage& message, std::vector<GnssFix>* out) {
  const std::optional<double> t = TimeOf(message);
  if (t && epoch_.time_of_day && std::abs(*t - *epoch_.time_of_day) > kSameEpochS) Close(out);
  if (t) epoch_.time_of_day = t;
  if (const auto* g = std::get_if<NmeaGga>(&message)) epoch_.gga = *g;
  if (const auto* r = std::get_if<NmeaRmc>(&message)) epoch_.rmc = *r;
  if (const auto* l = std::get_if<NmeaGll>(&message)) epoch_.gll = *l;
  if (const auto* v = std::get_if<NmeaVtg>(&message)) epoch_.vtg = *v;
  if (const auto* s = std::get_if<NmeaGsa>(&message)) epoch_.gsa.push_back(*s);
}

void NmeaEpochBuilder::Finish(std::vector<GnssFix>* out) { Close(out); }

std::optional<UtcDate> NmeaEpochBuilder::DateOf(const Epoch& e) {
  const double tod = *e.time_of_day;
  if (e.rmc && e.rmc->date) {
    last_date_ = e.rmc->date;
  } else if (last_date_ && tod < last_time_of_day_ - 43200.0) {
    last_date_ = NextUtcDay(*last_date_);  // the time of day wrapped: past midnight
  }
  if (last_date_) last_time_of_day_ = tod;
  return last_date_;
}

void NmeaEpochBuilder::Close(std::vector<GnssFix>* out) {
  Epoch e = std::move(epoch_);
  epoch_ = Epoch();
  // Sentences before the first time stamp of a stream (GSV, GSA) are no epoch.
  if (!e.time_of_day) return;
  const std::optional<UtcDate> date = DateOf(e);
  const std::optional<double> utc =
      date ? UtcToUnixSeconds(*date, *e.time_of_day) : std::optional<double>();
  if (!utc) {
    ++epochs_without_date_;
    return;
  }
  GnssFix fix = NmeaEpochFix(e.gga, e.rmc, e.gll, e.vtg, e.gsa);
  fix.utc = *utc;
  out->push_back(fix);
}

}  // namespace galio
