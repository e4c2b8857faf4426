#include "estimator/relocalization/map_frame_trajectory.h"

#include <cmath>
#include <limits>

namespace galio {

void MapFrameTrajectory::Add(double t, const Eigen::Isometry3d& T_odom_imu, int segment,
                             const std::optional<Eigen::Isometry3d>& T_map_imu_registered) {
  revolutions_.push_back({t, T_odom_imu, segment, T_map_imu_registered});
}

void MapFrameTrajectory::TransformOdometry(const Eigen::Isometry3d& T_new_old) {
  for (Revolution& r : revolutions_) r.T_odom_imu = T_new_old * r.T_odom_imu;
}

size_t MapFrameTrajectory::registered() const {
  size_t n = 0;
  for (const Revolution& r : revolutions_) n += r.T_map_imu.has_value();
  return n;
}

Trajectory MapFrameTrajectory::Poses() const {
  const int n = static_cast<int>(revolutions_.size());
  // The nearest registered revolution of the same segment before and after each one.
  std::vector<int> before(n, -1), after(n, -1);
  for (int i = 0, last = -1; i < n; ++i) {
    if (last >= 0 && revolutions_[last].segment != revolutions_[i].segment) last = -1;
    if (revolutions_[i].T_map_imu) last = i;
    before[i] = last;
  }
  for (int i = n - 1, next = -1; i >= 0; --i) {
    if (next >= 0 && revolutions_[next].segment != revolutions_[i].segment) next = -1;
    if (revolutions_[i].T_map_imu) next = i;
    after[i] = next;
  }
  Trajectory out;
  for (int i = 0; i < n; ++i) {
    const Revolution& r = revolutions_[i];
    if (r.T_map_imu) {
      out.push_back({r.t, *r.T_map_imu});
      continue;
    }
    const double dt_before =
        before[i] < 0 ? std::numeric_limits<double>::infinity() : r.t - revolutions_[before[i]].t;
    const double dt_after =
        after[i] < 0 ? std::numeric_limits<double>::infinity() : revolutions_[after[i]].t - r.t;
    if (!std::isfinite(dt_before) && !std::isfinite(dt_after)) continue;
    const Revolution& anchor = revolutions_[dt_before <= dt_after ? before[i] : after[i]];
    const Eigen::Isometry3d T_map_odom = *anchor.T_map_imu * anchor.T_odom_imu.inverse();
    out.push_back({r.t, T_map_odom * r.T_odom_imu});
  }
  return out;
}

}  // namespace galio
