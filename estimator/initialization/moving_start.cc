#include "estimator/initialization/moving_start.h"

#include <cmath>
#include <utility>

#include "estimator/imu/imu_preintegration.h"

namespace galio {

void MovingStart::Start(int revolutions, const NavState& state, const FeatureCloud& map_features) {
  frames_.clear();
  frames_.push_back({state, map_features});
  revolutions_ = revolutions;
  first_ = 0;
  left_ = revolutions;
  restarted_ = false;
}

bool MovingStart::Add(const NavState& state, const FeatureCloud& map_features, bool imu_gap) {
  frames_.push_back({state, map_features});
  --left_;
  // The preintegration runs from frame first_ + 1 to the last but one: a gap before frame
  // m = first_ + 1 or after the last but one is outside it.
  const size_t m = frames_.size() - 1;
  restarted_ = imu_gap && m >= first_ + 2 && left_ > 0;
  if (restarted_) {
    first_ = m - 1;
    left_ = revolutions_ - 1;  // frame m is the first after the new start
  }
  return left_ == 0;
}

MovingStart::Levelled MovingStart::Finish(const std::vector<ImuSample>& imu,
                                          const ImuNoiseConfig& noise) {
  // Gravity in the bootstrap frame from velocity change (header comment), with velocities
  // from the LiDAR positions by central differences.
  const size_t n = frames_.size();
  auto velocity = [&](size_t k) {
    const NavState& a = frames_[k - 1].state;
    const NavState& b = frames_[k + 1].state;
    return Eigen::Vector3d((b.T_world_imu.translation() - a.T_world_imu.translation()) /
                           (b.t - a.t));
  };
  const NavState& si = frames_[first_ + 1].state;
  const NavState& sj = frames_[n - 2].state;
  const PreintegratedImu pre =
      PreintegrateBetween(imu, si.t, sj.t, noise, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d g_est =
      (velocity(n - 2) - velocity(first_ + 1) - si.T_world_imu.rotation() * pre.delta_v()) /
      (sj.t - si.t);
  // The rotation (about the origin, zero yaw change) that turns g_est to -z.
  Eigen::Matrix3d R_fix =
      Eigen::Quaterniond::FromTwoVectors(-g_est.normalized(), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  const double yaw = std::atan2(R_fix(1, 0), R_fix(0, 0));
  R_fix = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_fix;
  Levelled out;
  out.T_fix = Eigen::Isometry3d::Identity();
  out.T_fix.linear() = R_fix;
  for (Frame& f : frames_) f.state.T_world_imu = out.T_fix * f.state.T_world_imu;
  out.state = frames_.back().state;
  out.state.v_world = velocity(n - 2);  // from the levelled positions: levelled already
  out.state.gyro_bias.setZero();
  out.state.accel_bias.setZero();
  out.frames = std::move(frames_);
  frames_.clear();
  first_ = 0;
  left_ = 0;
  restarted_ = false;
  return out;
}

}  // namespace galio
