// GPS fusion: the LiDAR-inertial odometry's poses as a pose graph in ENU, with the GPS fixes as
// unary constraints on the IMU poses (lever arm included), robust and gated.
//
//  - Before alignment the graph only collects: poses stay in the odometry frame and the
//    estimator reports that it is not aligned yet.
//  - Alignment without heading: once the drive is long enough that the fixes pin the yaw
//    (yaw_alignment.h; its sigma below max_alignment_yaw_sigma_deg), every pose is mapped into
//    ENU and the whole graph is optimised, which also refines the yaw, the offset and the tilt.
//  - Then each revolution extends the graph by its odometry increment, and each fix is
//    chi-square gated against the predicted antenna position (fix covariance plus the drift
//    the odometry may have gathered since the last accepted fix): multipath and NLOS jumps are
//    rejected and counted, not averaged in. Accepted fixes re-optimise the last horizon_s of
//    poses, older ones held.
//  - A long run of rejections is judged against the odometry since the last accepted fix: when
//    its own uncertainty (what its steps may have drifted as the graph weighs them: tracking,
//    degenerate, failed, re-anchored; bounded by the fixes' velocities where they hold the steps)
//    covers the disagreement, the prediction is what is wrong (after a long outage) and the graph
//    accepts the fixes again (recovery). When it does not and the fixes' own velocities cover
//    most of that time (a second witness: a jump or a multipath bias moves the positions, not
//    the Doppler), the GPS is judged wrong: its positions stay rejected however long they
//    persist, and each such stretch is a "gps_wrong" event (Events()). With the odometry as the
//    only witness (no Doppler), a persistent disagreement is believed, as an odometry drifting
//    beyond its own model needs. Gate and recovery: gps_fix_gate.h.
//  - A solve Ceres cannot use leaves the poses as they were, counted in failed_solves().
//  - The fixes' Doppler velocities constrain the antenna's displacement between consecutive
//    fixes (gps_displacement_factor.h), rejected positions included: the positions wander by
//    metres, the velocities do not, so they hold the trajectory's speed and course where the
//    odometry slips along a featureless road. A fix with a velocity re-optimises the graph
//    even when its position is rejected, so the gate's prediction follows.
//  - Loop closures (loop_closer.h) tie two revolutions' poses with a relative pose under a
//    robust loss: the pass of a street driven twice then agrees with the first.
//  - Finish() optimises the whole drive once more: the poses the map is built from.
// A fix at time t is attached to the first pose at or after t, with the odometry's motion
// between the two folded into the lever arm.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <vector>

#include "common/run_events.h"
#include "common/stamped_pose.h"
#include "estimator/gnss/gps_measurement.h"
#include "estimator/gnss/yaw_alignment.h"
#include "estimator/loop/loop_closer.h"
#include "estimator/recovery/gps_fix_gate.h"

namespace ceres {
class Problem;
}  // namespace ceres

namespace galio {

class PoseManifold;

struct GpsFusionConfig {
  GpsNoiseConfig noise;
  double min_alignment_distance_m = 30.0;    // travel before the yaw is estimated [m]
  int min_alignment_fixes = 10;              // fixes before the yaw is estimated [-]
  double max_alignment_yaw_sigma_deg = 1.0;  // align once the yaw is known this well [deg]
  // Feed the fixes' Doppler velocities back into the LiDAR-inertial window (RunPipeline): the
  // speed along a featureless road, which the LiDAR cannot see.
  bool velocity_aiding = true;
  // With them, the window's tilt random walk (WindowConfig::tilt_random_walk_deg): on 7 harbor
  // seeds 0.01 kept every drive within 5.2 m of the truth where 0 let one diverge by kilometres
  // and 0.03 gave two 9-15 m excursions [deg/sqrt(s)].
  double velocity_tilt_random_walk_deg = 0.01;
  double odometry_translation_sigma_m = 0.005;       // per revolution [m]
  double odometry_translation_sigma_per_m = 0.0001;  // plus this per metre of the step [m/m]
  // Per revolution [deg]; about the odometry's measured heading random walk (docs/tuning.md).
  double odometry_rotation_sigma_deg = 0.003;
  // Sigma multiples [-] of a degenerate / rejected registration's step: the fixes bend it there.
  double degenerate_sigma_scale = 30.0;
  double failed_sigma_scale = 100.0;
  double recovered_sigma_scale = 1e4;  // [-] of a recovery's step: metres of drift, 50 m sigma
  // Sigma along a degenerate step's weak directions [m]; the fixes' velocities hold them.
  double degenerate_direction_sigma_m = 0.5;
  // Fix heights near buildings are off by metres, so by default the odometry gives the height.
  bool use_height = false;
  // Loose priors [m], [deg] holding each pose at the odometry's height and tilt: loops bend them.
  double height_sigma_m = 1.0;
  double tilt_sigma_deg = 1.0;
  double gate_chi2 = 13.82;         // 2 dof (3 with use_height: 16.27) at 99.9 %: reject above [-]
  double prediction_sigma_m = 0.3;  // floor of the predicted antenna's sigma [m]
  double prediction_sigma_per_m = 0.01;  // its growth with travel since the last fix [m/m]
  int recovery_rejections = 20;          // this many rejections in a row: accept again [-]
  int recovery_fixes = 5;  // then take fixes ungated until this many pass the gate [-]
  double recovery_sigma_scale = 1000.0;  // odometry sigma multiple since the last good fix [-]
  double loss_scale = 3.0;               // Cauchy loss of a fix, in sigmas [-]
  // Scale (0, 1] [-] of a fix's information (not its gate): fix errors correlate over minutes.
  double fix_information_scale = 0.01;
  // Per-axis error of the trapezoid displacement of two fixes' velocities, turns and jerk [m].
  double velocity_model_sigma_m = 0.05;
  double max_velocity_gap_s = 1.5;  // fixes further apart give no displacement [s]
  double horizon_s = 30.0;          // poses re-optimised by each accepted fix [s]
  int max_iterations = 5;           // per accepted fix [-]
  int final_iterations = 30;        // Finish() [-]

  template <class V>
  void VisitParams(V& v) {
    v.Group("noise", &noise);
    v.Bool("velocity_aiding", &velocity_aiding,
           "feed the fixes' Doppler velocities into the LiDAR-inertial window once aligned");
    v.Double("velocity_tilt_random_walk_deg", &velocity_tilt_random_walk_deg, "deg/sqrt(s)", 0, 10,
             "with velocity aiding, the random walk of gravity's tilt in the map frame");
    v.Double("min_alignment_distance_m", &min_alignment_distance_m, "m", 0, 1e5,
             "travel before the odometry frame is aligned to ENU");
    v.Int("min_alignment_fixes", &min_alignment_fixes, "", 2, 100000,
          "fixes before the odometry frame is aligned to ENU");
    v.Double("max_alignment_yaw_sigma_deg", &max_alignment_yaw_sigma_deg, "deg", 0.001, 180,
             "align once the yaw is known this well");
    v.Double("odometry_translation_sigma_m", &odometry_translation_sigma_m, "m", 1e-6, 10,
             "odometry translation sigma per revolution");
    v.Double("odometry_translation_sigma_per_m", &odometry_translation_sigma_per_m, "m/m", 0, 1,
             "odometry translation sigma per metre travelled");
    v.Double("odometry_rotation_sigma_deg", &odometry_rotation_sigma_deg, "deg", 1e-6, 10,
             "odometry rotation sigma per revolution");
    v.Bool("use_height", &use_height, "the fixes' heights constrain the poses too");
    v.Double("height_sigma_m", &height_sigma_m, "m", 1e-4, 100,
             "without use_height: each pose keeps the odometry's height within this");
    v.Double("tilt_sigma_deg", &tilt_sigma_deg, "deg", 1e-5, 10,
             "without use_height: each pose keeps the odometry's tilt within this");
    v.Double("degenerate_sigma_scale", &degenerate_sigma_scale, "", 1, 1e6,
             "odometry sigma multiple of a revolution with a degenerate registration");
    v.Double("failed_sigma_scale", &failed_sigma_scale, "", 1, 1e6,
             "odometry sigma multiple of a revolution whose registration was rejected");
    v.Double("recovered_sigma_scale", &recovered_sigma_scale, "", 1, 1e9,
             "odometry sigma multiple of a revolution where the odometry was re-anchored");
    v.Double("degenerate_direction_sigma_m", &degenerate_direction_sigma_m, "m", 1e-4, 1e4,
             "odometry sigma per revolution along a degenerate registration's directions");
    v.Double("gate_chi2", &gate_chi2, "", 0.1, 1e6,
             "chi-square (2 dof, or 3 with use_height) above which a fix is rejected");
    v.Double("prediction_sigma_m", &prediction_sigma_m, "m", 0, 100,
             "floor of the predicted antenna position sigma in the gate");
    v.Double("prediction_sigma_per_m", &prediction_sigma_per_m, "m/m", 0, 1,
             "growth of the prediction sigma with travel since the last accepted fix");
    v.Int("recovery_rejections", &recovery_rejections, "", 1, 1000000,
          "rejections in a row after which fixes are accepted again");
    v.Int("recovery_fixes", &recovery_fixes, "", 1, 1000000,
          "after a recovery, fixes are taken ungated until this many pass the gate again");
    v.Double("recovery_sigma_scale", &recovery_sigma_scale, "", 1, 1e9,
             "in a recovery, odometry sigma multiple of the steps since the last accepted fix");
    v.Double("loss_scale", &loss_scale, "", 0.1, 100, "Cauchy loss scale of a fix, in sigmas");
    v.Double("fix_information_scale", &fix_information_scale, "", 1e-6, 1,
             "scale of a fix position's information in the optimisation (correlated errors)");
    v.Double("velocity_model_sigma_m", &velocity_model_sigma_m, "m", 0.001, 100,
             "error of the displacement integrated from two fixes' velocities, per axis");
    v.Double("max_velocity_gap_s", &max_velocity_gap_s, "s", 0.01, 100,
             "fixes further apart give no displacement constraint");
    v.Double("horizon_s", &horizon_s, "s", 0.1, 1e6, "poses re-optimised by each accepted fix");
    v.Int("max_iterations", &max_iterations, "", 1, 1000, "solver iterations per accepted fix");
    v.Int("final_iterations", &final_iterations, "", 1, 10000,
          "solver iterations of the final whole-drive optimisation");
  }
};

enum class FixVerdict { kUnused, kPending, kAccepted, kRejected };
const char* FixVerdictName(FixVerdict v);

struct FixRecord {
  GpsMeasurement measurement;
  FixVerdict verdict = FixVerdict::kPending;
  double chi2 = 0;  // gate statistic when gated
};

class GpsPoseGraph {
 public:
  GpsPoseGraph(const GpsFusionConfig& config, const Eigen::Vector3d& lever_arm_imu);
  ~GpsPoseGraph();

  // The odometry's pose of a new revolution (times increasing). Returns the pose in ENU once
  // aligned, otherwise in the odometry frame.
  enum class StepQuality { kTracking, kDegenerate, kFailed, kRecovered };
  // For a degenerate step, degenerate_body: the directions (unit, IMU frame at t) the
  // registration could not fix the position along; the step is then barely trusted along them
  // (degenerate_direction_sigma_m).
  Eigen::Isometry3d AddOdometry(double t, const Eigen::Isometry3d& T_odom_imu,
                                StepQuality quality = StepQuality::kTracking,
                                const std::vector<Eigen::Vector3d>& degenerate_body = {});
  // A fix with t at or before the last AddOdometry() time (later ones: std::invalid_argument).
  // One with a number that is not finite or a sigma not positive is rejected without entering
  // the graph or fixes() (counted in invalid() and rejected()).
  FixVerdict AddFix(const GpsMeasurement& fix);
  // Without use_height: the ENU height of the first IMU pose, e.g. the origin's height plus
  // the IMU's height above the road at the start [m].
  void SetStartHeight(double z_enu) { start_height_m_ = z_enu; }
  // The odometry frame changed (x_new = T x_old, e.g. re-levelled): the stored odometry poses
  // follow, so the increments stay those of one frame.
  void TransformOdometry(const Eigen::Isometry3d& T);
  // A relative pose between two revolutions given to AddOdometry (their exact times); throws
  // std::invalid_argument for a time that is not a revolution's. Re-optimises the recent poses
  // once aligned.
  void AddLoop(const LoopConstraint& loop);
  // Re-optimises the whole drive (call once at the end). False when the solution was unusable:
  // the poses stay as they were.
  bool Finish();

  bool aligned() const { return alignment_.has_value(); }
  const std::optional<YawAlignment>& alignment() const { return alignment_; }
  // Every pose as the graph holds it now (ENU once aligned).
  Trajectory Poses() const;
  Eigen::Isometry3d LatestPose() const;
  // The rotation from ENU into the odometry frame at the newest pose (the alignment's yaw and
  // what the graph has bent since).
  Eigen::Matrix3d OdometryFromEnu() const;
  // The pose of the revolution at exactly time t, nullopt when there is none.
  std::optional<Eigen::Isometry3d> PoseAt(double t) const;
  std::vector<LoopConstraint> Loops() const;
  const std::vector<FixRecord>& fixes() const { return fixes_; }
  int accepted() const { return accepted_; }
  int rejected() const { return rejected_; }
  int recovered() const { return gate_.recovered(); }
  // Optimisations whose solution Ceres could not use; the poses kept their previous values.
  int failed_solves() const { return failed_solves_; }
  int invalid() const { return invalid_; }  // fixes rejected as not finite (AddFix)
  // Whether the fixes are judged wrong now: a long run of them contradicts an odometry that
  // is not in doubt.
  bool gps_judged_wrong() const { return wrong_.has_value(); }
  // The stretches the fixes were judged wrong (kind "gps_wrong", action "rejected"), from the
  // first fix of the rejection run to the first accepted again; one still open lasts to its
  // last rejected fix.
  std::vector<RunEvent> Events() const;

 private:
  struct Node;
  struct Loop {
    size_t a = 0, b = 0;  // nodes, a < b
    LoopConstraint constraint;
  };
  // The node at exactly time t, or nodes_.size().
  size_t NodeAt(double t) const;
  struct Attachment {
    size_t node = 0;
    Eigen::Vector3d lever_arm = Eigen::Vector3d::Zero();  // antenna in the node's IMU frame
  };
  size_t FirstNodeAtOrAfter(double t) const;  // nodes_.size() when none
  Attachment Attach(double t) const;
  void TryAlign();
  // Re-optimises the poses from first_free on (the one before held). False when Ceres could
  // not use its solution (Summary::IsSolutionUsable): the poses then stay as they were.
  bool Optimize(size_t first_free, int iterations);
  // Optimize()'s residual blocks, in this order; the Add* return how many fixes and loops.
  void AddOdometrySteps(size_t first, ceres::Problem* problem) const;
  void AddLevelPriors(size_t first_free, ceres::Problem* problem) const;
  int AddLoops(size_t first, size_t first_free, PoseManifold* manifold,
               ceres::Problem* problem) const;
  int AddFixPositions(size_t first_free, ceres::Problem* problem) const;
  int AddFixDisplacements(size_t first, ceres::Problem* problem) const;
  // Without use_height: the alignment's vertical offset that puts the first pose at the
  // start height.
  void AnchorStartHeight();
  // Whether fixes k - 1 and k (both gated, accepted or rejected, with velocities, at most
  // max_velocity_gap_s apart) constrain the displacement between their poses; k_joins: fix k
  // is taken as gated already (the newest, being gated).
  bool HasVelocityPair(size_t k, bool k_joins = false) const;
  // The sigma of the displacement between fixes k - 1 and k from their velocities [m].
  double DisplacementSigma(size_t k) const;
  // The odometry's own uncertainty since the last accepted fix, up to the newest fix [m]: the
  // gate's floor plus what its steps may have drifted as the graph weighs them, tracking,
  // degenerate, failed or re-anchored (GpsFixGate::DoubtChi2).
  double OdometrySigmaSinceTrusted() const;
  // Fixes k - 1 and k watched the stretch between them: their velocities (HasVelocityPair),
  // or, with without_velocity and neither carrying one (a receiver without Doppler), their
  // being in the graph at most max_velocity_gap_s apart.
  bool WatchedPair(size_t k, bool k_joins, bool without_velocity) const;
  // The fraction of the time since the last accepted fix, up to the newest, that consecutive
  // fixes watched (WatchedPair) [-].
  double WatchedSinceTrusted(bool without_velocity) const;
  // Whether the odometry's antenna path since the last accepted fix contradicts the one the
  // fixes' velocities integrate to, at half the pairs of fixes or more (and at least
  // kMinContradictingPairs), each beyond kContradictionSigmas of its displacement sigma. The
  // graph's displacement terms are robust (Cauchy), so a diverged odometry outweighs them and
  // claims a small error however far it went: then it, not the GPS, is what is wrong.
  bool DopplerContradictsOdometrySinceTrusted() const;
  static constexpr double kContradictionSigmas = 4.0;
  static constexpr int kMinContradictingPairs = 3;
  // The gate's verdict on the newest fix: follows the stretch of fixes judged wrong.
  void TrackWrongFixes(GpsFixGate::Decision decision, double t, double offset_m, double sigma_m);
  Eigen::Isometry3d NodePose(size_t i) const;

  GpsFusionConfig config_;
  Eigen::Vector3d lever_arm_;
  std::vector<std::unique_ptr<Node>> nodes_;
  std::vector<FixRecord> fixes_;
  std::vector<Attachment> attachments_;  // per fix
  std::vector<Loop> loops_;
  std::optional<YawAlignment> alignment_;
  double start_height_m_ = 0;
  double travelled_m_ = 0;
  double travelled_at_last_fix_m_ = 0;
  GpsFixGate gate_;
  int accepted_ = 0, rejected_ = 0;
  size_t last_accepted_node_ = 0;
  size_t last_accepted_fix_ = 0;
  struct WrongStretch {
    double t_first = 0, t_last = 0;  // [s] the rejection run's first fix, its last so far
    int fixes = 0;                   // rejected in it
    double max_offset_m = 0;         // the largest distance from the prediction [m]
    double odometry_sigma_m = 0;     // what the odometry was good to when judged [m]
  };
  double rejection_run_start_t_ = 0;
  // The run of rejections began as a jump: its first fix's chi2 over kJumpChi2Factor times
  // the gate's, within max_velocity_gap_s of the last accepted fix (a drift crosses the gate
  // gradually). 10: an offset over 3 times the gate's radius.
  static constexpr double kJumpChi2Factor = 10.0;
  bool began_as_jump_ = false;
  std::optional<WrongStretch> wrong_;
  std::vector<RunEvent> events_;
  int failed_solves_ = 0;
  int invalid_ = 0;
};

}  // namespace galio
