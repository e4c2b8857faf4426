// The sliding window: the last `size` scan states (pose, velocity, biases) optimised jointly
// over IMU preintegration factors between consecutive states and the LiDAR registration of
// each scan (a pose constraint weighted by the registration's own information), so that where
// the LiDAR constrains a direction poorly (open harbor, a truck filling the view) the IMU
// carries it. What leaves the window is marginalised (Schur complement, marginalization.h) into
// a prior on the new oldest state, so the biases keep what every earlier scan said about them.
// The first state gets a prior from the config: tight on the pose (it defines the odometry
// frame), loose on velocity and biases. The direction of gravity in that frame is estimated
// too (imu_gravity_factor.h): a static start cannot tell a tilt from an accelerometer bias,
// the first turns can. `marginalize: false` keeps the older scheme for
// comparison: the oldest pose held fixed and its speed-bias re-centred on its last estimate.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <deque>
#include <memory>
#include <optional>

#include "estimator/factors/marginal_prior_factor.h"
#include "estimator/imu/imu_noise.h"
#include "estimator/imu/imu_preintegration.h"
#include "estimator/imu/nav_state.h"

namespace galio {

struct WindowConfig {
  int size = 10;                         // states in the window
  int max_iterations = 6;                // solver iterations per scan
  double lidar_information_scale = 1.0;  // < 1 discounts correlated registration points [-]
  // Floor of a LiDAR pose's translation sigma [m]; 1 cm let the IMU outvote the LiDAR.
  double lidar_min_translation_sigma_m = 0.005;
  double lidar_min_rotation_sigma_deg = 0.05;  // nor more than this [deg]
  bool marginalize = true;                     // Schur complement for what leaves the window
  bool estimate_gravity = true;                // gravity's direction is a window parameter
  // Gravity direction's prior at the first state [deg]; looser, tilt and accel bias wander.
  double prior_tilt_sigma_deg = 0.5;
  double prior_position_sigma_m = 1e-3;    // first state's position prior [m]
  double prior_rotation_sigma_deg = 0.01;  // first state's attitude prior [deg]
  double prior_velocity_sigma_mps = 0.05;  // first state's velocity prior [m/s]
  double prior_gyro_bias_sigma = 2e-3;     // first state's gyro bias prior [rad/s]
  double prior_accel_bias_sigma = 0.2;     // first state's accel bias prior [m/s^2]
  // The rear axle's sideways speed sigma [m/s] (lateral_velocity_factor.h); 0: off.
  double lateral_velocity_sigma_mps = 0.05;
  Eigen::Vector3d rear_axle_in_imu_m = Eigen::Vector3d(-1.35, 0.0, -1.02);  // scenes/vehicle.xml
  // Random walk of gravity's tilt in the world frame [deg/sqrt(s)], added to the prior at each
  // marginalisation; 0: the tilt is a constant. The frame is the map's, and the map is laid by
  // the state: where the LiDAR sees only the road, each revolution levels on ground the drift
  // itself laid, so the map bends and gravity's direction in it wanders (a tenth of a degree
  // per half minute on the open harbor), which a constant tilt cannot follow.
  double tilt_random_walk_deg = 0.0;
  // ... only across states whose registration left a direction weaker than this [m]: the
  // map bends where the LiDAR sees only the road, not where structure holds it.
  double tilt_walk_max_sigma_m = 0.05;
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
    v.Bool("marginalize", &marginalize,
           "marginalise leaving states (false: fix the oldest pose, re-centre its prior)");
    v.Bool("estimate_gravity", &estimate_gravity,
           "estimate the direction of gravity in the window (needs marginalize)");
    v.Double("prior_tilt_sigma_deg", &prior_tilt_sigma_deg, "deg", 1e-6, 30,
             "prior sigma of gravity's direction at the first state");
    v.Double("prior_position_sigma_m", &prior_position_sigma_m, "m", 1e-8, 100,
             "position prior sigma of the first state");
    v.Double("prior_rotation_sigma_deg", &prior_rotation_sigma_deg, "deg", 1e-8, 180,
             "attitude prior sigma of the first state");
    v.Double("prior_velocity_sigma_mps", &prior_velocity_sigma_mps, "m/s", 1e-6, 100,
             "velocity prior sigma of the first state (and of the oldest, unmarginalised)");
    v.Double("prior_gyro_bias_sigma", &prior_gyro_bias_sigma, "rad/s", 1e-8, 1,
             "gyro bias prior sigma of the first state (and of the oldest, unmarginalised)");
    v.Double("prior_accel_bias_sigma", &prior_accel_bias_sigma, "m/s^2", 1e-8, 10,
             "accel bias prior sigma of the first state (and of the oldest, unmarginalised)");
    v.Double("lateral_velocity_sigma_mps", &lateral_velocity_sigma_mps, "m/s", 0, 100,
             "sigma of the rear axle's sideways speed (0: no non-holonomic constraint)");
    v.Vec3("rear_axle_in_imu_m", &rear_axle_in_imu_m, "m",
           "centre of the rear axle in the IMU frame");
    v.Double("tilt_random_walk_deg", &tilt_random_walk_deg, "deg/sqrt(s)", 0, 10,
             "random walk of gravity's tilt in the map frame (0: constant)");
    v.Double("tilt_walk_max_sigma_m", &tilt_walk_max_sigma_m, "m", 1e-4, 100,
             "the tilt walks only across states whose registration is weaker than this");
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
  // `information` (6x6 in the PoseManifold tangent). `gyro` (the reading at the state's time,
  // bias included) enables the lateral-velocity constraint on the state.
  void Add(const NavState& initial, std::optional<PreintegratedImu> imu,
           const std::optional<Eigen::Isometry3d>& lidar_pose,
           const Eigen::Matrix<double, 6, 6>& information,
           const std::optional<Eigen::Vector3d>& gyro = std::nullopt);

  // A measured horizontal velocity of the newest state (HorizontalVelocityFactor): x and y of
  // the IMU's velocity in the world frame [m/s], with its sigma per axis [m/s].
  void ObserveNewestVelocity(const Eigen::Vector2d& v_world_xy, double sigma_mps);

  // Starts over (failure recovery): every state and the prior are dropped; the next Add begins
  // a new window whose first prior has these sigmas on velocity, biases and gravity's tilt
  // (the position and attitude ones are the config's).
  struct RestartSigmas {
    double velocity_mps = 0;  // [m/s]
    double gyro_bias = 0;     // [rad/s]
    double accel_bias = 0;    // [m/s^2]
    double tilt_deg = 0;      // [deg]
  };
  void Restart(const RestartSigmas& sigmas);

  // Optimises the window (with `marginalize: false`, every state but the oldest's pose). Returns
  // false when the solver failed (the states keep their previous values).
  bool Optimize();

  // The world frame changed: x_new = T x_old for every pose and velocity, and gravity's tilt
  // by tilt_change (to first order; ReLevel: T turns by Exp(-tilt), tilt_change = -tilt).
  void Transform(const Eigen::Isometry3d& T, const Eigen::Vector2d& tilt_change);

  // Gravity's direction in the world frame: the tilt [rad] about world x and y, and g itself.
  Eigen::Vector2d tilt() const { return Eigen::Vector2d(tilt_[0], tilt_[1]); }
  Eigen::Vector3d gravity() const;

  // The registration's weight as the window applies it (scaled, floored): S^T S = information.
  Eigen::Matrix<double, 6, 6> LidarSqrtInformation(const Eigen::Matrix<double, 6, 6>& info) const;

  const WindowConfig& config() const { return config_; }
  size_t size() const { return states_.size(); }
  bool empty() const { return states_.empty(); }
  NavState newest() const;
  NavState at(size_t i) const;
  // The prior on the oldest state (marginalisation, or the first state's), if any.
  const std::optional<LinearPrior>& prior() const { return prior_; }

 private:
  struct State;
  // The config's prior on the first state, and its velocity-and-biases part (also the oldest
  // state's prior when not marginalising).
  LinearPrior FirstPrior(const State& s) const;
  Eigen::Matrix<double, 9, 1> SpeedBiasPriorSigma() const;
  // Re-integrates the IMU where the bias estimate left the linearisation point far behind.
  void RepropagateImu();
  // Folds the oldest state into a prior on the next one; false leaves the prior unchanged.
  bool MarginalizeOldest();
  // Whether the state's registration fixes every translation direction to tilt_walk_max_sigma_m.
  bool FixedInEveryDirection(const State& s) const;

  WindowConfig config_;
  ImuNoiseConfig noise_;
  std::deque<std::unique_ptr<State>> states_;
  std::optional<LinearPrior> prior_;      // on states_.front() and the tilt
  double tilt_[2] = {0, 0};               // gravity's tilt, an ImuGravityFactor block [rad]
  std::optional<RestartSigmas> restart_;  // for the first prior after Restart
};

}  // namespace galio
