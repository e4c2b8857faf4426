#include "estimator/relocalization/relocalization_confirmer.h"

#include "common/units.h"

namespace galio {

bool FramesAgree(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                 const RelocalizationConfig& config) {
  const Eigen::Isometry3d d = a.inverse() * b;
  return d.translation().norm() <= config.agree_m &&
         RadToDeg(Eigen::AngleAxisd(d.rotation()).angle()) <= config.agree_deg;
}

std::optional<Eigen::Isometry3d> RelocalizationConfirmer::Add(const RelocalizationResult& r,
                                                              const Eigen::Isometry3d& T_odom_imu) {
  if (r.outcome != RelocalizationOutcome::kFound) {
    // A miss between two finds breaks the run (until confirmed: then it is only a miss).
    if (!confirmed_) run_.clear();
    return std::nullopt;
  }
  const Eigen::Isometry3d T_map_odom = r.T_map_imu * T_odom_imu.inverse();
  if (confirmed_) {
    if (!FramesAgree(run_.back(), T_map_odom, config_)) return std::nullopt;
    run_.back() = T_map_odom;
    return T_map_odom;
  }
  if (!run_.empty() && !FramesAgree(run_.back(), T_map_odom, config_)) run_.clear();
  run_.push_back(T_map_odom);
  if (static_cast<int>(run_.size()) < config_.confirmations) return std::nullopt;
  confirmed_ = true;
  run_ = {T_map_odom};
  return T_map_odom;
}

}  // namespace galio
