// Failure detection for the gate's blind spot. The gate (EstimatorConfig::gate_*) rejects a
// registration that jumps away from the IMU prediction: a wrong match. But when the state
// itself is wrong (the IMU carried it through a stretch the LiDAR could not see, and its speed
// drifted), later registrations disagree with it, the gate rejects them, the few it lets
// through pull too weakly, and the state never comes back: harbor runs so ended kilometres off.
//
// The two cases differ in what the registrations say about each other. Wrong matches come and
// go; a drifted state is contradicted by a steady run of confident registrations that agree
// among themselves (from one to the next they turn as the gyro says, and their positions lie
// on a smooth path: a parabola in time, within centimetres) on a velocity far from the
// state's, while the gate rejects at least half of them.
// Then the LiDAR is right, and the state is re-anchored on it (FailureDetector's anchor,
// failure_detector.h): the window restarts at the latest registration with the run's velocity.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace galio {

struct RecoveryConfig {
  bool enabled = true;
  int run_length = 10;  // confident, agreeing registrations to judge from [-]
  // within this span of time (weak registrations in between are skipped) [s]
  double max_run_span_s = 2.0;
  // Counts only with every position sigma below this [m]; looser let wrong runs re-anchor.
  double max_translation_sigma_m = 0.015;
  // The second tier: a run of registrations each fixed to this in every direction [m] (the
  // open quay's 2-5 cm) re-anchors only what they are sure of, the horizontal position and
  // velocity; height, tilt and heading stay the state's. At 5 cm re-anchoring everything bent
  // a harbor drive's height by 17 m; 0 turns the tier off.
  double horizontal_max_translation_sigma_m = 0.05;
  double max_rotation_mismatch_deg = 0.5;  // consecutive turns agree with the gyro to this [deg]
  // RMS of the run's positions about a parabola in time [m]; drifted de-skew scatters 0.1-0.2 m.
  double max_path_rms_m = 0.2;
  // Run velocity (the parabola's, at its end) this far from the state's: it drifted [m/s].
  double min_velocity_error_mps = 0.5;
  // Or the run's position this far from the state's: right speed, drifted position [m].
  double min_position_error_m = 0.5;
  // The re-anchored state's prior sigmas: gyro bias and tilt held, accel bias loose (the drift).
  double velocity_sigma_mps = 0.1;  // [m/s]
  double gyro_bias_sigma = 2e-4;    // [rad/s]
  double accel_bias_sigma = 0.2;    // [m/s^2]
  double tilt_sigma_deg = 0.1;      // [deg]

  template <class V>
  void VisitParams(V& v) {
    v.Bool("enabled", &enabled, "re-anchor the state when the LiDAR steadily contradicts it");
    v.Int("run_length", &run_length, "", 3, 1000,
          "confident, agreeing registrations a recovery is judged from");
    v.Double("max_run_span_s", &max_run_span_s, "s", 0.01, 100,
             "time the run of registrations may span");
    v.Double("max_translation_sigma_m", &max_translation_sigma_m, "m", 1e-4, 10,
             "a registration counts when every direction is this well fixed");
    v.Double("horizontal_max_translation_sigma_m", &horizontal_max_translation_sigma_m, "m", 0, 10,
             "a registration counts for a horizontal re-anchoring when every direction is this "
             "well fixed (0: off)");
    v.Double("max_rotation_mismatch_deg", &max_rotation_mismatch_deg, "deg", 1e-3, 90,
             "consecutive registrations turn as the gyro says to within this");
    v.Double("max_path_rms_m", &max_path_rms_m, "m", 1e-4, 10,
             "RMS residual of the run's positions about a parabola in time");
    v.Double("min_velocity_error_mps", &min_velocity_error_mps, "m/s", 1e-3, 100,
             "the run's velocity this far from the state's triggers a recovery");
    v.Double("min_position_error_m", &min_position_error_m, "m", 1e-3, 1000,
             "the run's position this far from the state's triggers a recovery");
    v.Double("velocity_sigma_mps", &velocity_sigma_mps, "m/s", 1e-4, 100,
             "velocity prior sigma of the re-anchored state");
    v.Double("gyro_bias_sigma", &gyro_bias_sigma, "rad/s", 1e-8, 1,
             "gyro bias prior sigma of the re-anchored state");
    v.Double("accel_bias_sigma", &accel_bias_sigma, "m/s^2", 1e-8, 10,
             "accelerometer bias prior sigma of the re-anchored state");
    v.Double("tilt_sigma_deg", &tilt_sigma_deg, "deg", 1e-6, 30,
             "prior sigma of gravity's tilt at the re-anchored state");
  }
};

class LockoutDetector {
 public:
  // Throws ConfigError for a configuration outside its documented ranges.
  explicit LockoutDetector(const RecoveryConfig& config);

  // One revolution: its registered pose; whether it counts (confident: see
  // max_translation_sigma_m); whether the gate rejected it; and the gyro's rotation since the
  // previous revolution (R_prev^T R). One that does not count is skipped; one that disagrees
  // with the run starts it over.
  void Observe(double t, const Eigen::Isometry3d& T_world_imu, bool counts, bool rejected,
               const Eigen::Matrix3d& dR_gyro);
  // True when the run is run_length long, its positions lie on a parabola (max_path_rms_m),
  // the gate rejected half of it or more, and its velocity or position at the last time is
  // min_velocity_error_mps / min_position_error_m or more from the state's.
  bool Triggered(const Eigen::Vector3d& p_state_world, const Eigen::Vector3d& v_state_world) const;
  // The velocity at the run's last time of a least-squares parabola through its positions
  // [m/s, world]; zero for fewer than three.
  Eigen::Vector3d Velocity() const { return Fit().velocity; }
  size_t run_length() const { return run_.size(); }
  void Reset() {
    run_.clear();
    gyro_since_last_.setIdentity();
  }

 private:
  struct Entry {
    double t;
    Eigen::Isometry3d T;
    bool rejected;
  };
  struct PathFit {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // at the last time [m]
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // at the last time [m/s]
    double rms_m = 0;                                    // residual [m]
  };
  bool Agrees(const Entry& e) const;
  PathFit Fit() const;

  RecoveryConfig config_;
  std::vector<Entry> run_;                                         // the last run_length at most
  Eigen::Matrix3d gyro_since_last_ = Eigen::Matrix3d::Identity();  // since run_.back()
};

}  // namespace galio
