// GPS fixes as position measurements of the antenna in the local ENU frame, weighted from
// what the receiver reports: sigma = DOP x user-equivalent range error (UERE).
#pragma once

#include <Eigen/Core>
#include <optional>

#include "common/local_enu.h"
#include "common/sensor_data.h"

namespace galio {

struct GpsNoiseConfig {
  double uere_m = 4.0;          // 1-sigma range error [m]; NEO-M8N: 2.5 m CEP at HDOP 0.7
  double vdop_over_hdop = 1.7;  // VDOP when the receiver reports none [-]
  double min_sigma_m = 0.5;     // no fix is trusted more than this per axis [m]
  int min_satellites = 5;       // fewer: the fix is not used [-]
  double max_hdop = 5.0;        // larger: the fix is not used [-]
  // Doppler velocity sigma per horizontal axis, 0: unused [m/s]; twice the data sheet's.
  double velocity_sigma_mps = 0.1;
  double min_course_speed_mps = 1.0;  // slower: the course is noise, the velocity not used [m/s]

  template <class V>
  void VisitParams(V& v) {
    v.Double("uere_m", &uere_m, "m", 0.01, 100, "user-equivalent range error, 1 sigma");
    v.Double("vdop_over_hdop", &vdop_over_hdop, "", 0.1, 10,
             "VDOP assumed as a multiple of HDOP when the receiver reports none");
    v.Double("min_sigma_m", &min_sigma_m, "m", 0.001, 100, "floor of a fix's sigma per axis");
    v.Int("min_satellites", &min_satellites, "", 3, 64, "fixes with fewer satellites are dropped");
    v.Double("max_hdop", &max_hdop, "", 0.1, 100, "fixes with a larger HDOP are dropped");
    v.Double("velocity_sigma_mps", &velocity_sigma_mps, "m/s", 0, 10,
             "sigma of the Doppler velocity over ground per axis (0: not used)");
    v.Double("min_course_speed_mps", &min_course_speed_mps, "m/s", 0, 100,
             "below this speed the course, so the velocity, is not used");
  }
};

struct GpsMeasurement {
  double t = 0;                                       // [s] dataset clock
  Eigen::Vector3d p_enu = Eigen::Vector3d::Zero();    // antenna [m]
  Eigen::Vector3d sigma_m = Eigen::Vector3d::Ones();  // east, north, up [m]
  // The horizontal velocity over ground (east, north) and its sigma per axis, when the
  // receiver reported speed and course and velocities are used.
  std::optional<Eigen::Vector2d> v_enu;  // [m/s]
  double v_sigma_mps = 0;
};

// The first of the fields a position is made of (time, latitude, longitude, altitude, geoid
// separation) that is not a finite number, nullptr when all are. A NaN compares false, so
// such a fix would pass every threshold and the gate; an infinite altitude is a NaN east and
// north after the ECEF rotation.
const char* NonFiniteField(const GnssFix& fix);

// nullopt for fixes without a position (NonFiniteField) or below the quality thresholds.
std::optional<GpsMeasurement> ToMeasurement(const GnssFix& fix, const LocalEnu& enu,
                                            const GpsNoiseConfig& config);

}  // namespace galio
