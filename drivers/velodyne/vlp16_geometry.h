// Firing geometry and timing of the Velodyne VLP-16 and Puck Hi-Res, shared by the packet
// decoder and encoder.
//
// Lasers are numbered 0..15 in firing order (the channel order of a data block). Elevations
// [deg]: VLP-16 -15, +1, -13, +3, ..., -1, +15 (2 deg steps, SENSORS.md); Puck Hi-Res -10,
// +0.67, -8.67, +2, ..., -0.67, +10 (4/3 deg steps; the same exact values as the Velodyne ROS
// driver's VLP16_hires_db.yaml). The ring is the laser's rank by elevation, 0 = lowest.
//
// Beam origins: each VLP-16 beam leaves from (0, 0, h) with h = +11.2 mm at -15 deg, linear in
// the elevation down to -11.2 mm at +15 deg (SENSORS.md; sensor_models/vlp16_model.h writes the
// same). For the Hi-Res no figure was at hand to check against a second source, and the ROS
// driver's Hi-Res table has no vertical offsets either, so h = 0 there.
//
// Frame: our LiDAR frame, x forward, y left, z up. The packet azimuth a (0.01 deg units,
// clockwise seen from above) is measured from +x, so a return at range r fires along
//   (r cos w cos a, -r cos w sin a, r sin w) + (0, 0, h).
// (SENSORS.md's packet axes x' = r cos w sin a, y' = r cos w cos a are these rotated:
// x = y', y = -x', z = z'.)
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace galio {

enum class VelodyneModel { kVlp16, kPuckHiRes };

struct VelodyneLaser {
  double elevation_deg = 0;
  double cos_w = 1, sin_w = 0;  // of the elevation
  double height_m = 0;          // beam origin above the sensor origin [m]
  uint16_t ring = 0;            // rank by elevation, 0 = lowest
};

class Vlp16Geometry {
 public:
  static constexpr int kLasers = 16;
  static constexpr double kFiringInterval_s = 2.304e-6;     // one laser to the next
  static constexpr double kSequenceInterval_s = 55.296e-6;  // 16 firings + recharge

  explicit Vlp16Geometry(VelodyneModel model);

  VelodyneModel model() const { return model_; }
  const VelodyneLaser& laser(int k) const { return lasers_[k]; }
  static int RingOfLaser(int laser) { return laser % 2 == 0 ? laser / 2 : 8 + laser / 2; }
  static int LaserOfRing(int ring) { return ring < 8 ? 2 * ring : 2 * (ring - 8) + 1; }

  // The point in the LiDAR frame of a return of `laser` at `range_m` along `azimuth_deg`.
  Eigen::Vector3d Point(int laser, double range_m, double azimuth_deg) const;
  // The inverse for a point of `laser`: range [m] and azimuth [deg, 0..360) from the beam's
  // origin. (The elevation is the laser's; only its horizontal direction is read from p.)
  void RangeAzimuth(int laser, const Eigen::Vector3d& p, double* range_m,
                    double* azimuth_deg) const;

 private:
  VelodyneModel model_;
  std::array<VelodyneLaser, kLasers> lasers_;
};

}  // namespace galio
