#include "estimator/gnss/gps_measurement.h"

#include <algorithm>
#include <cmath>

namespace galio {

std::optional<GpsMeasurement> ToMeasurement(const GnssFix& fix, const LocalEnu& enu,
                                            const GpsNoiseConfig& config) {
  if (fix.quality <= 0 || fix.satellites < config.min_satellites || !(fix.hdop > 0) ||
      fix.hdop > config.max_hdop || !std::isfinite(fix.latitude) || !std::isfinite(fix.longitude)) {
    return std::nullopt;
  }
  GpsMeasurement m;
  m.t = fix.t;
  m.p_enu = enu.ToEnu(fix.latitude, fix.longitude, fix.altitude_msl + fix.geoid_separation);
  // HDOP is the horizontal error over the range error (both axes together), so each axis gets
  // HDOP / sqrt(2).
  const double horizontal = std::max(config.min_sigma_m, fix.hdop * config.uere_m / std::sqrt(2.0));
  const double vdop = fix.vdop > 0 && fix.vdop < 99 ? fix.vdop : config.vdop_over_hdop * fix.hdop;
  const double vertical = std::max(config.min_sigma_m, vdop * config.uere_m);
  m.sigma_m << horizontal, horizontal, vertical;
  return m;
}

}  // namespace galio
