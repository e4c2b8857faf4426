// The sliding window: the last `size` scan states (pose, velocity, biases) optimised jointly
// over IMU preintegration factors between consecutive states and the LiDAR registration of
// each scan (a pose constraint weighted by the registration's own information), so that where
// the LiDAR constrains a direction poorly (open harbor, a truck filling the view) the IMU
// carries it. What leaves the window is kept as a prior on the new oldest state: its pose is
// held fixed, its velocity and biases get a Gaussian prior at their last estimate (so the
// biases keep being estimated as the window slides).
#pragma once

#include <deque>
#include <memory>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/imu/imu_noise.h"
#include "estimator/imu/imu_preintegration.h"
#include "estimator/imu/nav_state.h"

namespace galio {

struct WindowConfig {
  int size = 10;                        // states in the window
  int max_iterations = 6;               // solver iterations per scan
  double lidar_information_scale = 1.0;  // < 1 discounts correlated registration points [-]
  double lidar_min_translation_sigma_m = 0.01;  // no LiDAR pose is trusted more than this [m]
  double lidar_min_rotation_sigma_deg = 0.05;   // nor more than this [deg]
  double prior_velocity_sigma_mps = 0.05;   // anchor state's velocity prior [m/s]
  double prior_gyro_bias_sigma = 2e-3;      // anchor state's gyro bias prior [rad/s]
  double prior_accel_bias_sigma = 0.2;      // anchor state's accel bias prior [m/s^2]
  double repropagate_gyro_bias = 2e-3;   // re-integrate when the bias moved this far [rad/s]
  double repropagate_accel_bias = 0.05;  // [m/s^2]

  template <class V>
  void VisitParams(V& v) {
    v.Int("size", &size, "", 2, 100, "states in the sliding window");
    v.Int("max_iterations", &max_iterations, "", 1, 100, "solver iterations per scan");
    v.Double("lidar_information_scale", &lidar_information_scale, "", 1e-6, 1,
             "scale of the registration information (its points are correlated)");
    v.Double("lidar_min_translation_sigma_m", &lidar_min_translation_sigma_m, "m", 1e-5, 10,
             "floor of the LiDAR pose translation sigma");
    v.Double("lidar_min_rotation_sigma_deg", &lidar_min_rotation_sigma_deg, "deg", 1e-5, 10,
             "floor of the LiDAR pose rotation sigma");
    v.Double("prior_velocity_sigma_mps", &prior_velocity_sigma_mps, "m/s", 1e-6, 100,
             "velocity prior sigma of the window's oldest state");
    v.Double("prior_gyro_bias_sigma", &prior_gyro_bias_sigma, "rad/s", 1e-8, 1,
             "gyro bias prior sigma of the window's oldest state");
    v.Double("prior_accel_bias_sigma", &prior_accel_bias_sigma, "m/s^2", 1e-8, 10,
             "accel bias prior sigma of the window's oldest state");
    v.Double("repropagate_gyro_bias", &repropagate_gyro_bias, "rad/s", 0, 1,
             "gyro bias change that triggers re-integration");
    v.Double("repropagate_accel_bias", &repropagate_accel_bias, "m/s^2", 0, 10,
             "accel bias change that triggers re-integration");
  }
};

class SlidingWindow {
 public:
  SlidingWindow(const WindowConfig& config, const ImuNoiseConfig& noise);
  ~SlidingWindow();

  // Adds a state initialised at `initial`. `imu` integrates from the previous state to this
  // one (absent for the first state). The LiDAR pose, when given, constrains the state with
  // `information` (6x6 in the PoseManifold tangent).
  void Add(const NavState& initial, std::optional<PreintegratedImu> imu,
           const std::optional<Eigen::Isometry3d>& lidar_pose,
           const Eigen::Matrix<double, 6, 6>& information);

  // Optimises every state but the oldest's pose. Returns false when the solver failed (the states
  // keep their previous values).
  bool Optimize();

  // The world frame changed: x_new = T x_old for every pose and velocity; with accel_bias,
  // every state takes that bias (the one that goes with the new frame).
  void Transform(const Eigen::Isometry3d& T, const std::optional<Eigen::Vector3d>& accel_bias);

  size_t size() const { return states_.size(); }
  bool empty() const { return states_.empty(); }
  NavState newest() const;
  NavState at(size_t i) const;

 private:
  struct State;
  Eigen::Matrix<double, 6, 6> LidarSqrtInformation(const Eigen::Matrix<double, 6, 6>& info) const;

  WindowConfig config_;
  ImuNoiseConfig noise_;
  std::deque<std::unique_ptr<State>> states_;
};

}  // namespace galio
