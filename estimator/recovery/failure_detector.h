// Failure detection and recovery of the LiDAR-inertial odometry, one revolution at a time
// (Estimator::AddScan's third step, after the registration):
//  - the gate (registration_gate.h) rejects a registration that jumps away from the IMU
//    prediction: a wrong match, and the IMU carries the revolution;
//  - the lock-out detector (lockout_detector.h) catches the gate's blind spot, a state that
//    drifted: a steady run of confident registrations the gate rejects. The state is then
//    re-anchored on the LiDAR (the anchor below) and the window starts over from it. Runs of
//    registrations too weak for that (the open quay's) re-anchor the horizontal position and
//    velocity only.
// The GPS side's failure handling, the fix gate and its recovery, is gps_fix_gate.h.
#pragma once

#include <Eigen/Geometry>
#include <optional>

#include "estimator/imu/nav_state.h"
#include "estimator/recovery/lockout_detector.h"
#include "estimator/recovery/registration_gate.h"
#include "estimator/registration/scan_to_map.h"

namespace galio {

// What failure detection made of one revolution's registration.
struct FailureVerdict {
  bool accepted = false;  // the registration is fused (always, with an anchor)
  // A recovery: the IMU prediction with the registration's pose and the velocity of the run of
  // registrations that contradicted the state (for a horizontal one, only their horizontal
  // parts). The window restarts from it.
  std::optional<NavState> anchor;
  bool horizontal_anchor = false;  // the anchor kept the state's height, tilt and heading
  // The registration minus the IMU prediction, in the predicted IMU frame [m] (what the gate
  // judged); zero without a registration or without the IMU.
  Eigen::Vector3d offset_body = Eigen::Vector3d::Zero();
};

class FailureDetector {
 public:
  // Throws ConfigError for a recovery configuration outside its documented ranges.
  FailureDetector(const RegistrationGateLimits& gate, const RecoveryConfig& recovery);

  // With the IMU fused: the registration at t against the prediction from `state`.
  FailureVerdict Judge(double t, const NavState& state, const NavState& predicted,
                       const ScanToMapResult& reg);
  // Without the IMU (LiDAR-only odometry, a moving start's bootstrap): nothing to judge
  // against, a successful registration is taken.
  FailureVerdict Unchecked(double t, const ScanToMapResult& reg);

 private:
  RecoveryConfig config_;
  RegistrationGate gate_;
  LockoutDetector lockout_;     // registrations good to max_translation_sigma_m
  LockoutDetector horizontal_;  // good to horizontal_max_translation_sigma_m
};

}  // namespace galio
