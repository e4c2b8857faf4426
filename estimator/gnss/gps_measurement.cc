#include "estimator/gnss/gps_measurement.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"

namespace galio {

const char* NonFiniteField(const GnssFix& fix) {
  if (!std::isfinite(fix.t)) return "t";
  if (!std::isfinite(fix.latitude)) return "latitude";
  if (!std::isfinite(fix.longitude)) return "longitude";
  if (!std::isfinite(fix.altitude_msl)) return "altitude_msl";
  if (!std::isfinite(fix.geoid_separation)) return "geoid_separation";
  return nullptr;
}

std::optional<GpsMeasurement> ToMeasurement(const GnssFix& fix, const LocalEnu& enu,
                                            const GpsNoiseConfig& config) {
  if (fix.quality <= 0 || fix.satellites < config.min_satellites || !(fix.hdop > 0) ||
      fix.hdop > config.max_hdop || NonFiniteField(fix)) {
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
  // Course is clockwise from true north; within the ENU frame's few kilometres, true north and
  // the frame's north differ by well under a milliradian.
  if (config.velocity_sigma_mps > 0 && std::isfinite(fix.speed_mps) &&
      std::isfinite(fix.course_deg) && fix.speed_mps >= config.min_course_speed_mps) {
    const double c = DegToRad(fix.course_deg);
    m.v_enu = Eigen::Vector2d(fix.speed_mps * std::sin(c), fix.speed_mps * std::cos(c));
    m.v_sigma_mps = config.velocity_sigma_mps;
  }
  return m;
}

}  // namespace galio
