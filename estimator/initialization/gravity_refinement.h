// Gravity refinement while driving: the direction of gravity in the odometry frame, which a
// static start gets wrong by the accelerometer bias over g (0.2 m/s^2 of turn-on bias tilts the
// frame by over 1 deg). At rest tilt and bias are inseparable; once the vehicle has turned they
// separate, because the bias turns with the body and gravity does not.
//
// Each interval between consecutive states i, j (velocities from the LiDAR-inertial estimate)
// gives three linear equations in g (world) and the accelerometer bias ba:
//   v_j - v_i = g dt + R_i (dv(bg_i, ba_lin) + J_va (ba - ba_lin)),
// stacked over the last history_s seconds with a loose prior on ba, and solved by least
// squares (as in the visual-inertial initialisation of Qin et al., VINS-Mono). The tilt of the
// solution from -z is applied when its standard deviation from the equations is small.
#pragma once

#include <deque>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/imu/imu_preintegration.h"
#include "estimator/imu/nav_state.h"

namespace galio {

struct GravityRefinementConfig {
  bool enabled = true;
  double history_s = 120.0;           // intervals kept [s]
  double velocity_sigma_mps = 0.05;   // of a state's velocity [m/s]
  double accel_bias_prior_sigma = 0.3;  // loose prior on the bias [m/s^2]
  double max_tilt_sigma_deg = 0.3;    // apply only when the tilt is known this well [deg]
  double min_tilt_deg = 0.1;          // and is at least this large [deg]
  double interval_s = 5.0;            // solve this often [s]

  template <class V>
  void VisitParams(V& v) {
    v.Bool("enabled", &enabled, "re-estimate the gravity direction while driving");
    v.Double("history_s", &history_s, "s", 1, 1e5, "time span of the equations");
    v.Double("velocity_sigma_mps", &velocity_sigma_mps, "m/s", 1e-4, 10,
             "sigma of a state's velocity in the equations");
    v.Double("accel_bias_prior_sigma", &accel_bias_prior_sigma, "m/s^2", 1e-4, 10,
             "sigma of the prior on the accelerometer bias");
    v.Double("max_tilt_sigma_deg", &max_tilt_sigma_deg, "deg", 1e-4, 10,
             "apply the tilt only when its standard deviation is below this");
    v.Double("min_tilt_deg", &min_tilt_deg, "deg", 0, 10, "smaller tilts are not applied");
    v.Double("interval_s", &interval_s, "s", 0.1, 1e4, "time between solutions");
  }
};

struct GravityEstimate {
  Eigen::Vector3d g_world = Eigen::Vector3d::Zero();  // [m/s^2]
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  // [m/s^2]
  double tilt_rad = 0;        // angle of g_world from -z
  double tilt_sigma_rad = 0;  // its standard deviation from the equations
  // The rotation (no yaw) that takes g_world to -z: apply it to the frame.
  Eigen::Matrix3d R_fix = Eigen::Matrix3d::Identity();
  bool apply = false;  // tilt well known and large enough
};

class GravityRefinement {
 public:
  GravityRefinement(const GravityRefinementConfig& config, double gravity_mps2);

  // One interval between consecutive estimated states.
  void Add(const NavState& i, const NavState& j, const PreintegratedImu& imu);
  // Solves when interval_s has passed since the last solution (nullopt otherwise or when the
  // equations are too few).
  std::optional<GravityEstimate> MaybeSolve(double t);
  // The frame was rotated by R (x_new = R x_old): the stored equations follow.
  void Rotate(const Eigen::Matrix3d& R);

 private:
  struct Interval {
    double t = 0, dt = 0;
    Eigen::Matrix3d R_i;
    Eigen::Vector3d dv_world_i;  // v_j - v_i
    Eigen::Vector3d dv_body;     // corrected for the gyro bias, at ba_lin
    Eigen::Matrix3d J_va;
    Eigen::Vector3d ba_lin;
  };
  GravityRefinementConfig config_;
  double gravity_;
  std::deque<Interval> intervals_;
  double last_solve_t_ = -1e300;
  Eigen::Vector3d ba_prior_ = Eigen::Vector3d::Zero();
};

}  // namespace galio
