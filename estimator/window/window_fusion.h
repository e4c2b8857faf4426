// Fusion in the window, one revolution (Estimator::AddScan's fourth step, with the IMU): the
// IMU preintegrated since the last state and the registration, when failure detection accepted
// it, join the sliding window, which is solved; after a recovery the window starts over at the
// re-anchored state. What joined is kept as the revolution's record for the outage smoother.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "common/sensor_data.h"
#include "estimator/imu/imu_noise.h"
#include "estimator/imu/nav_state.h"
#include "estimator/recovery/failure_detector.h"
#include "estimator/window/fused_revolution.h"
#include "estimator/window/sliding_window.h"

namespace galio {

struct FusionInput {
  double t = 0;        // [s] the revolution's time
  NavState state;      // at the last revolution
  NavState predicted;  // the IMU's prediction at t
  FailureVerdict verdict;
  Eigen::Isometry3d T_world_imu_registered = Eigen::Isometry3d::Identity();
  // The registration's information as the window is to weigh it (PoseManifold tangent).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  double weakest_sigma_m = 0;           // the registration's [m] (ScanEstimate's)
  std::optional<Eigen::Vector3d> gyro;  // [rad/s] reading at t, bias included
  // A measured horizontal velocity at t (world frame) and its sigma per axis [m/s].
  std::optional<Eigen::Vector2d> velocity_xy;
  double velocity_sigma_mps = 0;
};

struct FusionResult {
  // The window's newest state; when the solve failed, its value before the solve (the
  // prediction, or the anchor), which the window kept.
  NavState state;
  bool solved = false;     // SlidingWindow::Optimize()'s answer
  FusedRevolution record;  // in the frame of the fusion: state and tilt are the caller's
};

class WindowFusion {
 public:
  WindowFusion(const ImuNoiseConfig& imu, const RecoveryConfig& recovery)
      : imu_(imu), recovery_(recovery) {}

  // `imu`: the samples from the last state to t (and one past).
  FusionResult Fuse(const FusionInput& in, const std::vector<ImuSample>& imu,
                    SlidingWindow* window) const;

 private:
  ImuNoiseConfig imu_;
  RecoveryConfig recovery_;
};

}  // namespace galio
