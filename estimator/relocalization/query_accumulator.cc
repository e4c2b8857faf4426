#include "estimator/relocalization/query_accumulator.h"

namespace galio {

void QueryAccumulator::Add(const FeatureCloud& features_imu, const Eigen::Isometry3d& T_odom_imu) {
  held_.push_back({features_imu, T_odom_imu});
  while (static_cast<int>(held_.size()) > revolutions_) held_.pop_front();
}

void QueryAccumulator::TransformOdometry(const Eigen::Isometry3d& T_new_old) {
  for (Held& h : held_) h.T_odom_imu = T_new_old * h.T_odom_imu;
}

FeatureCloud QueryAccumulator::Query() const {
  if (held_.empty()) return {};
  if (held_.size() == 1) return held_.back().features_imu;
  const Eigen::Isometry3d T_imu_odom = held_.back().T_odom_imu.inverse();
  FeatureCloud all;
  for (const Held& h : held_) {
    const Eigen::Isometry3d T = T_imu_odom * h.T_odom_imu;
    for (FeatureClass c : kAllFeatureClasses) {
      for (const Eigen::Vector3d& p : h.features_imu.Of(c)) all.Of(c).push_back(T * p);
    }
  }
  // At most twice the newest revolution's points of each class, spread over all of them: the
  // registration's cost stays that of about two revolutions.
  FeatureCloud out;
  for (FeatureClass c : kAllFeatureClasses) {
    out.Of(c) = ThinEvenly(all.Of(c), 2 * static_cast<int>(held_.back().features_imu.Of(c).size()));
  }
  return out;
}

}  // namespace galio
