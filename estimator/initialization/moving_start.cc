#include "estimator/initialization/moving_start.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <utility>

#include "estimator/imu/imu_preintegration.h"

namespace galio {

void MovingStart::Start(int revolutions, const NavState& state, const FeatureCloud& map_features) {
  frames_.clear();
  frames_.push_back({state, map_features, {}});
  revolutions_ = revolutions;
  first_ = 0;
  left_ = revolutions;
  restarted_ = false;
}

bool MovingStart::Add(const NavState& state, const FeatureCloud& map_features, bool imu_gap,
                      std::vector<Eigen::Vector3d> degenerate_translation) {
  frames_.push_back({state, map_features, std::move(degenerate_translation)});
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
  const Eigen::Vector3d dv_imu = si.T_world_imu.rotation() * pre.delta_v();
  Eigen::Vector3d g_est = (velocity(n - 2) - velocity(first_ + 1) - dv_imu) / (sj.t - si.t);
  Eigen::Vector3d v_last = velocity(n - 2);
  for (const Eigen::Vector3d& u : OpenDirections()) {
    g_est -= g_est.dot(u) * u;
    v_last += (velocity(first_ + 1).dot(u) + dv_imu.dot(u) - v_last.dot(u)) * u;
  }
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
  out.state.v_world = R_fix * v_last;
  out.state.gyro_bias.setZero();
  out.state.accel_bias.setZero();
  out.frames = std::move(frames_);
  frames_.clear();
  first_ = 0;
  left_ = 0;
  restarted_ = false;
  return out;
}

std::vector<Eigen::Vector3d> MovingStart::OpenDirections() const {
  // The directions left open in at least half the window's revolutions: the principal axes of
  // the sum of their outer products with weight above half the count.
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  int revolutions = 0;
  for (size_t k = first_ + 1; k < frames_.size(); ++k) {
    ++revolutions;
    for (const Eigen::Vector3d& u : frames_[k].degenerate_translation) S += u * u.transpose();
  }
  std::vector<Eigen::Vector3d> open;
  if (revolutions == 0) return open;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  const Eigen::Vector3d up = frames_.front().state.T_world_imu.rotation().col(2);
  for (int i = 2; i >= 0; --i) {
    if (es.eigenvalues()(i) < 0.5 * revolutions) break;
    Eigen::Vector3d u = es.eigenvectors().col(i);
    // Only a direction along the road: a vertical one would take g's own direction away.
    if (std::abs(u.dot(up)) > 0.5) continue;
    // Not flattened against `up`: that is the mean specific force's direction, tilted by the
    // very acceleration this corrects, while u lies along the road the registration saw.
    open.push_back(u);
  }
  return open;
}

}  // namespace galio
