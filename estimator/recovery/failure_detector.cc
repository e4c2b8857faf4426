#include "estimator/recovery/failure_detector.h"

#include <cmath>

namespace galio {
namespace {

// The second tier's detector: the same run, of registrations fixed to the looser sigma (when
// the tier is off, FixedTo counts none of them).
RecoveryConfig HorizontalTier(RecoveryConfig c) {
  if (c.horizontal_max_translation_sigma_m > 0) {
    c.max_translation_sigma_m = c.horizontal_max_translation_sigma_m;
  }
  return c;
}

// Whether the registration is fixed to `sigma_m` in every direction.
bool FixedTo(const ScanToMapResult& reg, double sigma_m) {
  return reg.success && sigma_m > 0 &&
         reg.degeneracy.translation_eigenvalues.minCoeff() >= std::pow(sigma_m, -2);
}

}  // namespace

FailureDetector::FailureDetector(const RegistrationGateLimits& gate, const RecoveryConfig& recovery)
    : config_(recovery), gate_(gate), lockout_(recovery), horizontal_(HorizontalTier(recovery)) {}

FailureVerdict FailureDetector::Judge(double t, const NavState& state, const NavState& predicted,
                                      const ScanToMapResult& reg) {
  FailureVerdict v;
  v.accepted = reg.success;
  if (reg.success) {
    v.offset_body = (predicted.T_world_imu.inverse() * reg.T_world_imu).translation();
    v.accepted = gate_.Passes(t, state.t, predicted.T_world_imu, reg.T_world_imu);
  }
  if (config_.enabled) {
    const Eigen::Matrix3d dR_gyro =
        state.T_world_imu.rotation().transpose() * predicted.T_world_imu.rotation();
    lockout_.Observe(t, reg.T_world_imu, FixedTo(reg, config_.max_translation_sigma_m), !v.accepted,
                     dR_gyro);
    // Not flagged degenerate either: the quay's sliding registrations claim 3-5 cm along the
    // road and scatter by half a metre from one revolution to the next.
    horizontal_.Observe(
        t, reg.T_world_imu,
        FixedTo(reg, config_.horizontal_max_translation_sigma_m) && !reg.degeneracy.degenerate,
        !v.accepted, dR_gyro);
    const Eigen::Vector3d& p = predicted.T_world_imu.translation();
    if (lockout_.Triggered(p, predicted.v_world)) {
      // Re-anchored on the registration, with the run's velocity; biases and tilt start from
      // their estimates (under the recovery's priors, SlidingWindow::Restart).
      v.anchor = predicted;
      v.anchor->T_world_imu = reg.T_world_imu;
      v.anchor->v_world = lockout_.Velocity();
    } else if (horizontal_.Triggered(p, predicted.v_world)) {
      // Weaker registrations: their height and tilt are the ground's, which the drifted state
      // laid itself, so only where the vehicle is on the map and how fast it moves are taken.
      v.anchor = predicted;
      v.anchor->T_world_imu.translation().head<2>() = reg.T_world_imu.translation().head<2>();
      v.anchor->v_world.head<2>() = horizontal_.Velocity().head<2>();
      v.horizontal_anchor = true;
    }
    if (v.anchor) {
      lockout_.Reset();
      horizontal_.Reset();
      v.accepted = true;
    }
  }
  if (v.accepted) gate_.Accepted(t);
  return v;
}

FailureVerdict FailureDetector::Unchecked(double t, const ScanToMapResult& reg) {
  FailureVerdict v;
  v.accepted = reg.success;
  if (v.accepted) gate_.Accepted(t);
  return v;
}

}  // namespace galio
