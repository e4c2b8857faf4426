// The LiDAR-inertial estimator: plain sensor structs in, state and map out.
//
// Per revolution, AddScan reads like the pipeline, one call per step:
//   PredictAndDeskew  the IMU's motion over the scan, the features de-skewed along it (SE(3)
//                     spline) and those on moving objects dropped (free_space_image.h);
//   Register          scan-to-map registration (Ceres, point-to-line / point-to-plane), the
//                     IMU prediction as a prior;
//   DetectFailure     the registration gate and the lock-out detector (recovery/);
//   Fuse              the sliding window (IMU preintegration + registration,
//                     window/window_fusion.h), or the LiDAR alone while bootstrapping;
//   ReLevelIfDue      the frame turned so that gravity points down -z again, when due
//                     (initialization/relevel_schedule.h);
//   RecordFused       what the window fused, for the outage smoother;
//   UpdateMap         the features into the local map, once later revolutions looked through
//                     their place;
//   Report            the revolution's ScanEstimate: status, feature and match counts.
// The first revolution initialises instead (Initialize: static, or a moving start,
// initialization/moving_start.h).
// Feed IMU samples first: AddScan needs the IMU up to the scan's last firing.
// Sensor gaps are states (recovery/sensor_gaps.h): a short IMU gap is bridged in the
// preintegration; where a longer one (or no IMU at all) leaves a revolution uncovered it
// follows the LiDAR alone (constant velocity, as without the IMU) and the window restarts once
// the IMU covers a revolution again. TakeEvents hands over what happened.
#pragma once

#include <Eigen/Geometry>
#include <deque>
#include <limits>
#include <optional>
#include <vector>

#include "common/run_events.h"
#include "common/sensor_data.h"
#include "estimator/deskew/deskewer.h"
#include "estimator/estimator_config.h"
#include "estimator/frontend/scan_features.h"
#include "estimator/imu/imu_propagator.h"
#include "estimator/imu/nav_state.h"
#include "estimator/initialization/moving_start.h"
#include "estimator/initialization/relevel_schedule.h"
#include "estimator/mapping/moving_point_filter.h"
#include "estimator/mapping/voxel_map.h"
#include "estimator/recovery/failure_detector.h"
#include "estimator/recovery/sensor_gaps.h"
#include "estimator/registration/scan_to_map.h"
#include "estimator/window/fused_revolution.h"
#include "estimator/window/sliding_window.h"
#include "estimator/window/window_fusion.h"

namespace galio {

// kRecovered: the LiDAR steadily contradicted the state and the state was re-anchored on it
// (lockout_detector.h); the pose jumped by the drift it had accumulated.
enum class EstimatorStatus {
  kInitializing,
  kTracking,
  kDegenerate,
  kRegistrationFailed,
  kRecovered
};
const char* EstimatorStatusName(EstimatorStatus s);

struct ScanEstimate {
  double t = 0;  // [s] the scan's last firing: the state's time
  NavState state;
  EstimatorStatus status = EstimatorStatus::kInitializing;
  bool static_start = false;                // initialised from a static IMU window
  int edges = 0, surfaces = 0, ground = 0;  // features used
  int poles = 0;                            // narrow objects' returns used (as vertical lines)
  int correspondences = 0;
  int moving = 0;  // edges and surfaces dropped as on moving objects (free_space_image.h)
  // For a degenerate registration: the directions it could not fix the position along, unit
  // vectors in the IMU/body frame at t (a featureless road: along the road).
  std::vector<Eigen::Vector3d> degenerate_translation_body;
  // What the failure gate judged: the registration minus the IMU prediction, in the predicted
  // IMU frame [m] (x forward: a featureless road lets it slide along x); zero without a
  // registration or before the IMU is fused.
  Eigen::Vector3d registration_offset_body = Eigen::Vector3d::Zero();
  // The registration's weakest position sigma [m]: 1/sqrt of the smallest eigenvalue of its
  // position information with rotation free; infinite when some direction is not fixed at all.
  double weakest_sigma_m = std::numeric_limits<double>::infinity();
  double frontend_ms = 0, registration_ms = 0, window_ms = 0, total_ms = 0;
  // The sliding window's solve at this revolution was usable (SlidingWindow::Optimize); false:
  // the window kept its states as before the solve and `state` is the prediction (or the
  // re-anchored state). True where no window was solved (LiDAR alone, bootstrap).
  bool window_solved = true;
  double relevelled_deg = 0;  // the frame was turned this much to re-level it with gravity
  // Set when it was: x_new = frame_change * x_old. Earlier outputs move by it too, so the whole
  // trajectory stays in one frame (the map moved the same way).
  std::optional<Eigen::Isometry3d> frame_change;
  // What the window fused at this revolution (in the frame after any frame_change), for the
  // outage smoother; nullopt while the IMU is not fused (LiDAR-only, bootstrap).
  std::optional<FusedRevolution> fused;
};

// A measured horizontal velocity of the IMU in the estimator's world frame (Estimator::
// AddVelocity): a GNSS receiver's Doppler velocity over ground, turned from ENU into the
// odometry frame by whoever knows the alignment between them (the GPS pose graph).
struct MeasuredVelocity {
  double t = 0;                                          // [s]
  Eigen::Vector2d v_world_xy = Eigen::Vector2d::Zero();  // [m/s]
  double sigma_mps = 0;                                  // per axis [m/s]
};

class Estimator {
 public:
  Estimator(const EstimatorConfig& config, const Eigen::Isometry3d& T_imu_lidar);

  void AddImu(const ImuSample& sample);
  // A measured horizontal velocity of the IMU in the estimator's world frame (a GNSS Doppler
  // velocity turned into it): joins the window at the revolution that ends within
  // velocity_max_offset_s of its time, the next one AddScan processes.
  void AddVelocity(const MeasuredVelocity& v) { pending_velocity_ = v; }
  // Processes one revolution; nullopt while the estimator cannot initialise yet.
  std::optional<ScanEstimate> AddScan(const LidarScan& scan);
  // The same with the revolution's features already extracted by a FeatureExtractor with this
  // config's `features` (e.g. on another thread while the previous revolution is processed:
  // the front end needs nothing of the state). frontend_ms: what extracting took [ms], counted
  // in the revolution's time as if done here.
  std::optional<ScanEstimate> AddScan(const LidarScan& scan, const ScanFeatures& features,
                                      double frontend_ms);

  // The sensor gaps found since the last call (sensor_gaps.h); `final`: the run has ended.
  std::vector<RunEvent> TakeEvents(bool final = false) { return gaps_.Take(final); }

  bool initialized() const { return initialized_; }
  const NavState& state() const { return state_; }
  const VoxelMap& map() const { return map_; }
  // The motion the revolution last given to AddScan was de-skewed along (nullopt before the
  // first scan): Deskewer::Apply with it and t_ref = scan.t_end puts all the revolution's
  // points, not only the features, in the IMU frame at its end, for the map builder.
  const std::optional<ScanMotion>& last_motion() const { return last_motion_; }
  // The last revolution's de-skewed map features in the IMU frame at its end (as they went into
  // the local map when it was accepted), for loop closure's keyframes.
  const FeatureCloud& last_map_features() const { return last_map_features_; }

 private:
  // One revolution on its way through AddScan's steps.
  struct Revolution {
    explicit Revolution(const LidarScan& s) : scan(s) {}
    const LidarScan& scan;
    bool fuse = false;  // the IMU is fused (not LiDAR-only, not a moving start's bootstrap)
    NavState predicted;
    FeatureCloud registration_set, map_set;  // de-skewed, in the IMU frame at scan.t_end
    ScanToMapResult reg;
    // The registration's information as fused (without its degenerate directions when
    // project_degenerate).
    Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
    FailureVerdict verdict;
    bool map_rebuilt = false;  // the bootstrap re-seeded the map in a corrected frame
    ScanEstimate out;
  };
  // AddScan's steps (see the top of this file).
  void PredictAndDeskew(const ScanFeatures& features, Revolution* r);
  void Register(Revolution* r) const;
  void DetectFailure(Revolution* r);
  void Fuse(Revolution* r);
  void ReLevelIfDue(Revolution* r);
  void RecordFused(Revolution* r) const;
  void UpdateMap(Revolution* r);
  void Report(Revolution* r) const;

  bool Initialize(const LidarScan& scan, const ScanFeatures& features, ScanEstimate* out);
  // Body motion over [scan.t_start, scan.t_end] and the predicted state at scan.t_end.
  // fuse: with the IMU (else constant velocity).
  ScanMotion PredictMotion(const LidarScan& scan, bool fuse, NavState* predicted) const;
  // The IMU samples cover [state_.t, t_end] with no step longer than max_step [s].
  bool ImuCovers(double t_end, double max_step) const;
  // After a LiDAR-only stretch: the window starts over at the last (LiDAR) state.
  void RestartWindow();
  // Features in the IMU frame at scan.t_end: for registration, and the denser set for the map.
  void DeskewFeatures(const ScanFeatures& features, const ScanMotion& motion, double t_ref,
                      FeatureCloud* for_registration, FeatureCloud* for_map) const;
  // Without the IMU fused: the registration is the state (velocity from the last two), and a
  // moving start's bootstrap collects it.
  NavState FollowLidar(Revolution* r);
  // The pending measured velocity, when it is near t, into the window's input.
  void TakeMeasuredVelocity(double t, FusionInput* in);
  void InsertScan(const FeatureCloud& features_body, const Eigen::Isometry3d& T_world_imu);
  void TrimImu();
  // Turns the whole estimate (map, window, states) about the current position so that the
  // window's gravity points down the frame's -z again (relevel.h).
  Eigen::Isometry3d ReLevel();
  // Moving start: gravity from the LiDAR-only revolutions and the IMU (moving_start.h), frame,
  // map and window corrected; returns the levelled state and the frame's turn, T_fix.
  NavState FinishBootstrap(Eigen::Isometry3d* T_fix);

  EstimatorConfig config_;
  Eigen::Isometry3d T_imu_lidar_;
  FeatureExtractor extractor_;
  Deskewer deskewer_;
  ScanToMap registration_;
  ImuPropagator propagator_;
  VoxelMap map_;
  SlidingWindow window_;
  FailureDetector failures_;
  WindowFusion fusion_;
  ReLevelSchedule relevel_;
  MovingStart moving_start_;  // the LiDAR-only revolutions of a moving start
  MovingPointFilter moving_;
  SensorGapMonitor gaps_;
  std::optional<MeasuredVelocity> pending_velocity_;  // AddVelocity's, not yet fused
  bool imu_lost_ = false;       // revolutions went LiDAR-only for want of IMU: restart the window
  std::vector<ImuSample> imu_;  // recent samples, sorted by time
  bool initialized_ = false;
  NavState state_;
  std::optional<ScanMotion> last_motion_;   // the de-skew motion of the last revolution
  FeatureCloud last_map_features_;          // and its map features (body frame)
  std::optional<NavState> previous_state_;  // the state one scan earlier (velocity, CV model)
};

}  // namespace galio
