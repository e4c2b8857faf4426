// Synthetic GNSS constellations: circular Keplerian orbits with the nominal plane layout of GPS
// and GLONASS, giving satellite ECEF positions at a GPS time. Not an almanac of the real sky;
// what matters for a receiver model is a realistic number of satellites and geometry (DOP).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace galio {

enum class GnssSystem { kGps, kGlonass };

struct ConstellationConfig {
  bool gps = true;  // NEO-M8N default: GPS + GLONASS (+ QZSS/SBAS, not modelled)
  bool glonass = true;
  int gps_satellites = 31;  // operational GPS satellites (the baseline is 24 in 6 planes)

  template <class V>
  void VisitParams(V& v) {
    v.Bool("gps", &gps, "track GPS satellites");
    v.Bool("glonass", &glonass, "track GLONASS satellites");
    v.Int("gps_satellites", &gps_satellites, "", 24, 36, "GPS satellites over 6 planes");
  }
};

struct SatelliteOrbit {
  GnssSystem system = GnssSystem::kGps;
  int prn = 0;  // NMEA id: GPS 1..32, GLONASS 65..96 (as u-blox numbers them)
  double semi_major_axis_m = 0;
  double inclination_rad = 0;
  double raan_rad = 0;      // right ascension of the ascending node at GPS time 0
  double arg_lat0_rad = 0;  // argument of latitude at GPS time 0
  double mean_motion_radps = 0;
};

class Constellation {
 public:
  explicit Constellation(const ConstellationConfig& config);

  const std::vector<SatelliteOrbit>& satellites() const { return satellites_; }
  // ECEF position [m] of satellite `index` at GPS time `gps_s` [s since 1980-01-06].
  // Light time and the Sagnac effect are not applied: the receiver model makes and solves its
  // pseudoranges with this one geometry, so they would only cancel.
  Eigen::Vector3d PositionEcef(int index, double gps_s) const;

 private:
  std::vector<SatelliteOrbit> satellites_;
};

}  // namespace galio
