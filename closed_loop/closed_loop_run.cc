#include "closed_loop/closed_loop_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

#include "apps/run_pipeline.h"
#include "closed_loop/clearance.h"
#include "closed_loop/drive_outputs.h"
#include "closed_loop/drive_report.h"
#include "closed_loop/epoch_fixes.h"
#include "closed_loop/estimator_feed.h"
#include "closed_loop/fault_reports.h"
#include "closed_loop/localization_output.h"
#include "closed_loop/map_steering.h"
#include "closed_loop/recorded_form.h"
#include "closed_loop/track_measures.h"
#include "closed_loop/verdict.h"
#include "common/local_enu.h"
#include "common/stop_request.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "drivers/files/staged_directory.h"
#include "drivers/files/tum_io.h"
#include "evaluation/trajectory_metrics.h"
#include "sensor_models/gnss/fix_error_stats.h"
#include "sensor_models/gnss/utc_time.h"
#include "sim/dataset_meta.h"
#include "sim/drive_recorder.h"
#include "sim/drive_session.h"
#include "sim/ray_caster.h"
#include "sim/scene.h"
#include "sim/session.h"

namespace galio {
namespace {

// The scene and what is built from it once, for the whole drive.
struct World {
  explicit World(const DriveRequest& r)
      : scene(SessionScene(r.scenario
                               ? ScenarioScene(*r.scenario, SceneSeed(r.config.sim.session, r.seed))
                               : LoadScene(r.scene, SceneSeed(r.config.sim.session, r.seed)),
                           r.config.sim.session, r.seed)),
        caster(scene),
        origin(scene.origin.latitude, scene.origin.longitude, scene.origin.altitude) {}
  Scene scene;
  RayCaster caster;
  LocalEnu origin;
};

// The LiDAR-IMU extrinsic the estimator is given: the true one, or wrong as configured.
Eigen::Isometry3d GivenExtrinsic(const DriveRequest& r) {
  Eigen::Isometry3d T = r.config.sim.extrinsics.T_imu_lidar();
  const ExtrinsicError& e = r.config.closed_loop.extrinsic_error;
  T.linear() =
      Eigen::AngleAxisd(DegToRad(e.rotation_deg), e.axis_vector()).toRotationMatrix() * T.linear();
  T.translation() += e.lever_m;
  return T;
}

// The estimator's inputs as `galio estimate` derives them from the drive's recording.
DatasetInfo RecordedInfo(const World& world, const DriveRequest& r) {
  const Vlp16Model lidar(r.config.sim.lidar, r.seed);
  return AsRecorded(DatasetMeta(
      {world.scene, r.config.sim, r.seed, lidar.period_s(), GivenExtrinsic(r), false, {}},
      SimulationSummary()));
}

// The drive's final estimate against the truth (`galio evaluate`'s figures). (Not the online
// one: it changes frame when the GPS aligns; what the controller got is measured in the route
// frame instead, localization_*.)
void EstimateErrors(const Trajectory& truth, const Trajectory& estimate, DriveSummary* s) {
  s->ape_enu_mean_m = s->ape_enu_max_m = s->ape_se3_mean_m = s->ape_se3_max_m = s->rpe_100m_pct =
      std::numeric_limits<double>::quiet_NaN();
  if (estimate.size() < 3) return;
  EvaluationConfig c;
  try {
    c.alignment = AlignmentMode::kNone;
    const EvaluationResult enu = EvaluateTrajectory(truth, estimate, c);
    s->ape_enu_mean_m = enu.position_error_m.mean;
    s->ape_enu_max_m = enu.position_error_m.max;
    c.alignment = AlignmentMode::kSe3;
    const EvaluationResult se3 = EvaluateTrajectory(truth, estimate, c);
    s->ape_se3_mean_m = se3.position_error_m.mean;
    s->ape_se3_max_m = se3.position_error_m.max;
    if (!se3.segments.empty() && se3.segments.front().segments > 0) {
      s->rpe_100m_pct = se3.segments.front().translation_pct;
    }
  } catch (const std::runtime_error&) {
    // Too little overlap to measure: left NaN.
  }
}

PipelineOptions DrivePipelineOptions(const DriveRequest& r, const DatasetInfo& info) {
  PipelineOptions o;
  o.name = "drive";
  o.quiet = r.quiet;
  o.write_map = r.write_map;
  o.use_gps = r.config.closed_loop.use_gps;
  o.origin = info.origin;
  o.origin_on_road = true;  // the scene's origin is the route's start on the road
  o.dataset = "closed-loop drive of " + r.scene + ", seed " + std::to_string(r.seed);
  o.start_time_utc = r.config.sim.start_time_utc;
  o.map = r.map;
  o.map_dir = r.map_dir;
  return o;
}

class ClosedLoop {
 public:
  ClosedLoop(const DriveRequest& r, const World& world, const StagedDirectory& run)
      : r_(r),
        loop_(r.config.closed_loop),
        world_(world),
        start_unix_(ParseIso8601Utc(r.config.sim.start_time_utc)),
        session_(world.scene, r.config.sim, r.seed, world.caster, world.origin, start_unix_,
                 r.duration_s),
        info_(RecordedInfo(world, r)),
        pipeline_(r.config.estimator, info_.T_imu_lidar, info_.gnss_lever_arm_m,
                  DrivePipelineOptions(r, info_), run),
        feed_(&pipeline_, r.config.estimator),
        output_(r.config.estimator.imu),
        track_(session_.vehicle().follower().path(), session_.vehicle().follower().geometry()),
        clearance_(world.scene, session_.vehicle()),
        log_(run.Path("controller.csv")),
        faults_(r.faults, r.seed) {
    if (!r.record_dir.empty()) recorder_.emplace(r.record_dir, r.overwrite);
    session_.SetFaults(&faults_);
    session_.SetPoseSource([this](double t) { return ControllerPose(t); });
  }

  void Drive(const DriveProgressFn& progress);
  DriveSummary Finish(const StagedDirectory& run);
  const DriveTraces& traces() const { return traces_; }

 private:
  std::optional<Eigen::Isometry3d> ControllerPose(double t);
  std::string LostBecause(const std::optional<LocalizationSample>& s) const;
  void Sense(const SensorBatch& batch);
  void EstimateDue(bool drain);
  void Process(int k, LidarScan scan);
  void Publish(const ScanEstimate& e);
  void Measure();
  void HoldAfterSafeStop();

  const DriveRequest& r_;
  const ClosedLoopConfig& loop_;
  const World& world_;
  double start_unix_;
  DriveSession session_;
  DatasetInfo info_;
  RunPipeline pipeline_;
  EstimatorFeed feed_;
  LocalizationOutput output_;
  TrackMeasures track_;
  Clearance clearance_;
  ControllerLog log_;
  DeviceFaults faults_;
  DriveTraces traces_;
  std::optional<DriveRecorder> recorder_;
  // What the receiver reported, against the truth: the study of GPS quality reads it.
  FixErrorStats fix_errors_;
  int satellites_used_ = 0, satellites_nlos_ = 0;

  int next_revolution_ = 0;
  std::optional<LidarScan> pending_scan_;  // ray-cast, waiting for its IMU
  int skipped_ = 0;
  // The route frame: its revolution's time, its pose as the odometry holds it now, and (for the
  // measures only) where it lies in the world.
  std::optional<double> anchor_t_;
  std::optional<Eigen::Isometry3d> odometry_anchor_, T_world_route_;
  MapSteering map_steering_;  // a drive in a saved map
  bool taught_given_ = false;
  double next_measure_t_ = 0;
  int measures_ = 0, logged_ = 0;
  std::optional<double> safe_stop_t_;
  std::string safe_stop_reason_;
  double standing_since_ = 0;
};

std::string ClosedLoop::LostBecause(const std::optional<LocalizationSample>& s) const {
  char why[160];
  if (!s) return "no localisation output";
  if (s->age_s > loop_.max_estimate_age_s) {
    std::snprintf(why, sizeof(why), "the newest estimate is %.2f s old (max_estimate_age_s %.2f)",
                  s->age_s, loop_.max_estimate_age_s);
    return why;
  }
  if (s->failed_in_row >= loop_.max_failed_revolutions) {
    std::snprintf(why, sizeof(why), "%d revolutions in a row not registered: the estimator is lost",
                  s->failed_in_row);
    return why;
  }
  return "";
}

std::optional<Eigen::Isometry3d> ClosedLoop::ControllerPose(double t) {
  const double tau = t - loop_.latency_s;
  const std::optional<LocalizationSample> s = output_.At(tau);
  const Eigen::Isometry3d T_world_true = session_.vehicle().T_world_body();
  if (!safe_stop_t_ && loop_.pose != SteeringPose::kTruth) {
    const std::string lost = LostBecause(s);
    if (!lost.empty()) {
      safe_stop_t_ = t;
      safe_stop_reason_ = lost;
      standing_since_ = t;
      if (!r_.quiet)
        std::fprintf(stderr, "\ndrive: safe stop at t = %.2f s: %s\n", t, lost.c_str());
    }
  }
  if (s && T_world_route_) {
    Eigen::Isometry3d T_route_est = s->T_route_imu;
    T_route_est.translation() += loop_.output_offset_m;
    const Eigen::Isometry3d T_route_true = T_world_route_->inverse() * session_.truth().Pose(s->t);
    log_.Add(t, *s, T_route_est, T_route_true, T_world_route_->inverse() * T_world_true,
             safe_stop_t_.has_value());
    traces_.t_localization.push_back(s->t);
    traces_.localization_m.push_back(log_.last_error_m());
    if (logged_++ % 10 == 0)
      traces_.estimate.push_back((*T_world_route_ * T_route_est).translation());
    if (!safe_stop_t_ && loop_.pose != SteeringPose::kTruth) return *T_world_route_ * T_route_est;
  }
  if (safe_stop_t_) return std::nullopt;
  return T_world_true;  // the reference drive: steering on the truth
}

void ClosedLoop::Sense(const SensorBatch& batch) {
  for (const ImuSample& raw : batch.imu) {
    if (recorder_) recorder_->AddImu(raw);
    const ImuSample sample = AsRecorded(raw);
    feed_.AddImu(sample);
    output_.AddImu(sample);
  }
  for (const GnssEpochRecord& epoch : batch.gnss) {
    if (recorder_) recorder_->AddGnss(epoch);
    if (epoch.valid) fix_errors_.Add(epoch.antenna_fix_enu, epoch.antenna_true_enu);
    satellites_used_ += epoch.satellites_used;
    satellites_nlos_ += epoch.satellites_nlos;
    if (!r_.config.closed_loop.use_gps) continue;
    for (const GnssFix& fix : DecodeEpochFixes(epoch.sentences, start_unix_)) feed_.AddFix(fix);
  }
}

void ClosedLoop::EstimateDue(bool drain) {
  for (;;) {
    if (!pending_scan_) {
      const int k = next_revolution_;
      if (!session_.RevolutionReady(k)) return;
      // Due once the revolution has ended and its processing time has passed.
      if (!drain && session_.time() < session_.RevolutionStart(k + 1) + loop_.processing_s) return;
      pending_scan_.emplace();
      if (!session_.Scan(k, r_.threads, &*pending_scan_)) {
        pending_scan_.reset();  // the sensor sent nothing of it: neither recorded nor estimated
        ++next_revolution_;
        continue;
      }
    }
    // After an IMU gap the revolution waits for the sample past its end, as estimate's does.
    if (!drain && !feed_.HasImuPast(pending_scan_->t_end)) return;
    LidarScan scan = std::move(*pending_scan_);
    pending_scan_.reset();
    Process(next_revolution_++, std::move(scan));
  }
}

void ClosedLoop::Process(int k, LidarScan scan) {
  ThrowIfStopRequested();
  if (recorder_) recorder_->AddScan(k, scan);
  RecordTimes(&scan);
  std::string skipped;
  const std::optional<ScanEstimate> e = feed_.AddScan(std::move(scan), &skipped);
  if (!skipped.empty()) {
    ++skipped_;
    if (!r_.quiet) std::fprintf(stderr, "\ndrive: revolution %d skipped: %s\n", k, skipped.c_str());
  }
  if (e) Publish(*e);
}

void ClosedLoop::Publish(const ScanEstimate& e) {
  if (e.frame_change && odometry_anchor_) odometry_anchor_ = *e.frame_change * *odometry_anchor_;
  const double t_ready = e.t + loop_.processing_s;
  // The route frame is where the car stood when it started to drive: the newest revolution
  // the controller has before it leaves (the estimate settles while the car stands, so that is
  // better than the first). Only the measures need to know where that is in the world.
  if (!anchor_t_ || t_ready + loop_.latency_s <= r_.config.sim.vehicle.static_start_s) {
    anchor_t_ = e.t;
    odometry_anchor_ = e.state.T_world_imu;
    T_world_route_ = Levelled(session_.truth().Pose(e.t));
  }
  Eigen::Isometry3d T_out = e.state.T_world_imu, T_anchor = *odometry_anchor_;
  if (r_.map && loop_.pose != SteeringPose::kOdometry) {
    if (e.frame_change) map_steering_.TransformOdometry(*e.frame_change);
    const bool first_find = !taught_given_ && pipeline_.last_pose() && loop_.teach_and_repeat;
    if (first_find) {
      const PathFollower& follower = session_.vehicle().follower();
      map_steering_.SetTaughtRoute(TaughtRouteOnMap(follower.path(), track_.path_length_m(),
                                                    *T_world_route_,
                                                    follower.geometry().rear_axle_body, *r_.map));
      taught_given_ = true;
    }
    const MapSteering::Pose p =
        map_steering_.Update(e.state.T_world_imu, pipeline_.last_pose(), *odometry_anchor_);
    if (first_find && !r_.quiet) {
      std::fprintf(stderr, "\ndrive: %s\n", map_steering_.TaughtSummary().c_str());
    }
    T_out = p.T_out;
    T_anchor = p.T_anchor;
  } else if (loop_.pose != SteeringPose::kOdometry && pipeline_.last_pose()) {
    T_out = *pipeline_.last_pose();
    if (const std::optional<Eigen::Isometry3d> a = pipeline_.graph().PoseAt(*anchor_t_)) {
      T_anchor = *a;
    }
  }
  output_.Publish(t_ready, e, T_out, T_anchor, pipeline_.graph().aligned());
}

void ClosedLoop::Measure() {
  const double t = session_.time();
  if (t < next_measure_t_) return;
  next_measure_t_ = t + 0.01 - 1e-9;
  const Eigen::Isometry3d T = session_.vehicle().T_world_body();
  if (session_.vehicle().phase() == VehicleSim::Phase::kDrive) {
    traces_.t_track.push_back(t);
    traces_.cross_track_m.push_back(track_.Add(T));
  }
  if (t >= 0) clearance_.Add(t, T);
  if (t >= 0 && ++measures_ % 10 == 0) {  // every 0.1 s for the path figure
    traces_.t_truth.push_back(t);
    traces_.truth.push_back(T.translation());
  }
}

void ClosedLoop::HoldAfterSafeStop() {
  if (!safe_stop_t_) return;
  const double t = session_.time();
  if (std::abs(session_.vehicle().speed_mps()) > 0.01) {
    standing_since_ = t;
  } else if (t - standing_since_ >= loop_.stop_hold_s) {
    char at[64];
    std::snprintf(at, sizeof(at), "safe stop at t = %.2f s: ", *safe_stop_t_);
    session_.End(at + safe_stop_reason_);
  }
}

void ClosedLoop::Drive(const DriveProgressFn& progress) {
  SensorBatch batch;
  double reported = -1;
  for (;;) {
    ThrowIfStopRequested();
    batch.clear();
    const bool stepped = session_.Step(&batch);
    Sense(batch);
    if (!stepped) break;
    EstimateDue(false);
    Measure();
    HoldAfterSafeStop();
    if (progress) {
      const double f = r_.duration_s > 0 ? session_.time() / r_.duration_s : track_.fraction();
      if (f >= reported + 0.01) {
        reported = f;
        progress(std::clamp(f, 0.0, 1.0));
      }
    }
  }
  // The revolutions the drive covered but did not get to: estimated too (they no longer
  // steer), so the recording and the run hold the same revolutions.
  EstimateDue(true);
}

DriveSummary ClosedLoop::Finish(const StagedDirectory& run) {
  const PipelineSummary p = pipeline_.Finish();
  DriveSummary s;
  s.simulated_s = session_.time();
  s.ended_because = session_.ended_because();
  s.completed = s.ended_because.empty();
  s.safe_stop = safe_stop_t_.has_value();
  s.safe_stop_t = safe_stop_t_.value_or(0.0);
  s.safe_stop_reason = safe_stop_reason_;
  s.cross_track_mean_m = track_.mean_m();
  s.cross_track_max_m = track_.max_m();
  s.route_fraction = track_.fraction();
  s.localization_mean_m = log_.mean_error_m();
  s.localization_max_m = log_.max_error_m();
  s.revolutions = p.revolutions;
  s.skipped_revolutions = skipped_;
  s.median_ms = p.median_ms;
  s.p99_ms = p.p99_ms;
  s.gps_aligned = p.gps_aligned;
  s.gps_fixes = p.gps_fixes;
  s.gps_used = p.gps_used;
  s.gps_rejected = p.gps_rejected;
  s.gps_error = fix_errors_.Summarize();
  s.gps_nlos_pct = satellites_used_ > 0 ? 100.0 * satellites_nlos_ / satellites_used_
                                        : std::numeric_limits<double>::quiet_NaN();
  s.clearance_min_m = clearance_.min_m();
  s.clearance_t = clearance_.closest_t();
  s.closest_obstacle = clearance_.closest();
  s.collision = clearance_.collided();
  s.events = p.events;
  // Each fix the graph rejected, as an event of its own for the faults' detection (a short
  // jump is rejected fix by fix without the GPS being judged wrong as a whole).
  std::vector<RunEvent> seen = p.events;
  for (const FixRecord& f : pipeline_.graph().fixes()) {
    if (f.verdict != FixVerdict::kRejected) continue;
    char detail[96];
    std::snprintf(detail, sizeof(detail), "the fix at %.1f s (gate statistic %.0f)",
                  f.measurement.t, f.chi2);
    seen.push_back({f.measurement.t, 0.0, "gps_rejected", "rejected", detail});
  }
  std::stable_sort(seen.begin(), seen.end(),
                   [](const RunEvent& a, const RunEvent& b) { return a.t_s < b.t_s; });
  s.faults = ReportFaults(faults_.faults(), seen);
  log_.Close();
  const Trajectory truth = SampleTruth(session_.truth(), r_.config.sim.ground_truth_rate_hz);
  WriteTum(run.Path("truth.tum"), truth);
  EstimateErrors(truth, ReadTum(run.Path("trajectory.tum")), &s);
  for (double d = 0; d <= track_.path_length_m(); d += 1.0) {
    const Eigen::Vector2d p = session_.vehicle().follower().path().At(d).p;
    traces_.route.emplace_back(p.x(), p.y(), 0.0);
  }
  if (recorder_) {
    recorder_->Finish(session_, world_.scene, r_.config.sim, r_.seed, GivenExtrinsic(r_),
                      ClosedLoopMetaSection(r_.config.closed_loop));
  }
  return s;
}

}  // namespace

DriveRequest ScenarioRequest(const Scenario& s) {
  DriveRequest r;
  r.scene = s.scene;
  r.seed = s.seed;
  r.duration_s = s.duration_s;
  r.write_map = false;
  r.scenario = &s;
  r.faults = s.faults;
  if (s.extrinsic_error) r.config.closed_loop.extrinsic_error = *s.extrinsic_error;
  ParamSet params = ParamSet::Of(&r.config);
  for (const std::string& set : s.sets) params.SetAssignment(set);
  return r;
}

DriveSummary RunClosedLoop(const DriveRequest& request, const DriveProgressFn& progress) {
  const auto wall_start = WallClock::now();
  CheckDriveConfig(request.config);
  if (request.out_dir.empty()) throw ConfigError("--out RUN is required");
  StagedDirectory run(request.out_dir, request.overwrite);
  const World world(request);
  auto loop = std::make_unique<ClosedLoop>(request, world, run);
  loop->Drive(progress);
  DriveSummary summary = loop->Finish(run);
  summary.wall_s = SecondsSince(wall_start);
  std::vector<Criterion> criteria;
  if (request.scenario) {
    criteria = Judge(request.scenario->pass, summary);
    summary.passed = AllPass(criteria);
    for (const Criterion& c : criteria) {
      if (!c.pass)
        summary.failed_criteria.push_back(c.name + ": " + c.measured + " (" + c.expected + ")");
    }
    WriteVerdictJson(run.Path("verdict.json"), *request.scenario, summary, criteria);
  }
  WriteDriveJson(run.Path("drive.json"), request, summary);
  WriteDriveReport(run.Path(""), request, summary, loop->traces(),
                   request.scenario ? &criteria : nullptr);
  ThrowIfStopRequested();  // the last moment the run can still leave nothing behind
  run.Commit();
  return summary;
}

}  // namespace galio
