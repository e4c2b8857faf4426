#include "estimator/relocalization/scan_context.h"

#include <cmath>
#include <limits>

namespace galio {

Eigen::Matrix3d Levelled(const Eigen::Matrix3d& R_world_imu) {
  return Eigen::AngleAxisd(-Heading(R_world_imu), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
         R_world_imu;
}

ScanContext DescribePlace(const FeatureCloud& features_imu, const Eigen::Matrix3d& R_level_imu,
                          const ScanContextConfig& c) {
  ScanContext d = ScanContext::Zero(c.rings, c.sectors);
  const double ring_m = c.max_range_m / c.rings;
  const double sector_rad = 2.0 * M_PI / c.sectors;
  for (const auto* points : {&features_imu.edges, &features_imu.surfaces, &features_imu.ground}) {
    for (const Eigen::Vector3d& p_imu : *points) {
      const Eigen::Vector3d p = R_level_imu * p_imu;
      const double range = p.head<2>().norm();
      if (range >= c.max_range_m || range < 1e-3) continue;
      const int ring = std::min(c.rings - 1, static_cast<int>(range / ring_m));
      const double azimuth = std::atan2(p.y(), p.x()) + M_PI;  // [0, 2 pi]
      const int sector = std::min(c.sectors - 1, static_cast<int>(azimuth / sector_rad));
      const float height = static_cast<float>(std::max(0.0, p.z() + c.sensor_height_m));
      d(ring, sector) = std::max(d(ring, sector), std::max(height, 1e-3f));
    }
  }
  return d;
}

std::pair<double, int> PlaceDistance(const ScanContext& a, const ScanContext& b) {
  const int sectors = static_cast<int>(a.cols());
  Eigen::VectorXf norm_a(sectors), norm_b(sectors);
  for (int j = 0; j < sectors; ++j) {
    norm_a[j] = a.col(j).norm();
    norm_b[j] = b.col(j).norm();
  }
  double best = 1.0;
  int best_k = 0;
  for (int k = 0; k < sectors; ++k) {
    double sum = 0;
    int used = 0;
    for (int j = 0; j < sectors; ++j) {
      const int jb = (j + k) % sectors;
      if (norm_a[j] <= 0 || norm_b[jb] <= 0) continue;
      sum += 1.0 - a.col(j).dot(b.col(jb)) / (norm_a[j] * norm_b[jb]);
      ++used;
    }
    // Columns empty in one only count as unrelated: a shift that overlaps little is no match.
    const int occupied = std::max<int>((norm_a.array() > 0).count(), (norm_b.array() > 0).count());
    if (occupied == 0) continue;
    const double distance = (sum + (occupied - used)) / occupied;
    if (distance < best) {
      best = distance;
      best_k = k;
    }
  }
  return {best, best_k};
}

}  // namespace galio
