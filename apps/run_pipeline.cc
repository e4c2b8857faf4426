#include "apps/run_pipeline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "apps/gps_input.h"
#include "apps/status_table.h"
#include "common/stop_request.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "drivers/files/events_csv.h"
#include "drivers/files/file_output.h"
#include "drivers/files/map_io.h"
#include "drivers/files/tum_io.h"
#include "maps/map_store.h"

namespace galio {
namespace {

// With the fixes' velocities fed into the window, gravity's tilt in the map is observable
// through them, so it may follow the map where it bends (WindowConfig::tilt_random_walk_deg);
// without them nothing would hold it.
EstimatorConfig WithVelocityAiding(EstimatorConfig config, bool use_gps) {
  if (use_gps && config.gps.velocity_aiding) {
    config.window.tilt_random_walk_deg = config.gps.velocity_tilt_random_walk_deg;
  }
  return config;
}

}  // namespace

RunPipeline::RunPipeline(const EstimatorConfig& config, const Eigen::Isometry3d& T_imu_lidar,
                         const Eigen::Vector3d& gnss_lever_arm_m, const PipelineOptions& options,
                         const StagedDirectory& run)
    : config_(config),
      T_imu_lidar_(T_imu_lidar),
      options_(options),
      run_(run),
      estimator_(WithVelocityAiding(config, options.use_gps), T_imu_lidar),
      graph_(config.gps, gnss_lever_arm_m),
      gnss_lever_arm_m_(gnss_lever_arm_m),
      printer_(options.name, stderr, !options.quiet) {
  events_.SetListener([this](const RunEvent& e) { printer_(e); });
  if (options.write_map) {
    map_.emplace(config.map_output, T_imu_lidar);
    map_keyframes_.emplace(config.map_output.keyframes);
    if (!options.map || options.extend) session_map_.emplace(config.loop, config.gps);
  }
  if (options.map) {
    in_map_.emplace(options.map, options.map_dir, config, run, &events_);
    const Georeference& g = options.map->georeference;
    // The fixes in the map's ENU, so that they are a prior where the map is.
    if (g.georeferenced)
      options_.origin = DatasetOrigin{g.latitude_deg, g.longitude_deg, g.altitude_m};
  }
  if (options.use_gps && config.loop.enabled && !options.map) loops_.emplace(config.loop);
  if (!options.use_gps && config.smoother.enabled && !options.map) {
    smoother_.emplace(config.smoother, config.window.lateral_velocity_sigma_mps,
                      config.window.rear_axle_in_imu_m);
  }
  if (options_.origin) {
    origin_ = options_.origin;
    enu_.emplace(origin_->latitude, origin_->longitude, origin_->altitude);
  }
  timing_ = OpenOrThrow(run.Path("timing.csv"), "w");
  std::fprintf(timing_, "t,milliseconds\n");
  status_ = OpenOrThrow(run.Path("status.csv"), "w");
  std::fputs(StatusHeader().c_str(), status_);
}

RunPipeline::~RunPipeline() {
  if (timing_) std::fclose(timing_);
  if (status_) std::fclose(status_);
}

void RunPipeline::AddFix(const GnssFix& fix) {
  if (!options_.use_gps || fix.mode < 2) return;
  if (const char* field = NonFiniteField(fix)) {  // before it can become the ENU origin
    RunEvent e;
    e.t_s = std::isfinite(fix.t) ? fix.t : last_ ? last_->t : 0.0;
    e.kind = "gps_invalid";
    e.action = "rejected";
    e.detail = std::string("a fix whose ") + field + " is not a number" +
               (std::isfinite(fix.t) ? "" : " (time unknown: the last revolution's)");
    events_.Add(std::move(e));
    return;
  }
  if (!enu_) {
    origin_ = DatasetOrigin{fix.latitude, fix.longitude, fix.altitude_msl + fix.geoid_separation};
    enu_.emplace(origin_->latitude, origin_->longitude, origin_->altitude);
  }
  if (auto m = ToMeasurement(fix, *enu_, config_.gps.noise)) {
    pending_fixes_.push_back(*m);
    ++gps_fixes_;
  }
}

std::optional<ScanEstimate> RunPipeline::AddScan(const LidarScan& scan) {
  SetStartHeight(scan);
  FeedVelocity(scan);
  std::optional<ScanEstimate> e = estimator_.AddScan(scan);
  TakeEstimatorEvents(false);
  return AfterEstimate(scan, std::move(e));
}

std::optional<ScanEstimate> RunPipeline::AddScan(const LidarScan& scan,
                                                 const ScanFeatures& features, double frontend_ms) {
  SetStartHeight(scan);
  FeedVelocity(scan);
  std::optional<ScanEstimate> e = estimator_.AddScan(scan, features, frontend_ms);
  TakeEstimatorEvents(false);
  return AfterEstimate(scan, std::move(e));
}

void RunPipeline::TakeEstimatorEvents(bool final) {
  for (RunEvent& e : estimator_.TakeEvents(final)) events_.Add(std::move(e));
}

void RunPipeline::CheckGpsOutage(double t_fix, double t_revolution) {
  if (!gps_seen_t_) gps_seen_t_ = t_revolution;  // the run's start
  const double gap = t_fix - *gps_seen_t_;
  if (gap > config_.gaps.gps_outage_s) {
    RunEvent e;
    e.t_s = *gps_seen_t_;
    e.duration_s = gap;
    e.kind = "gps_outage";
    e.action = "odometry_only";
    char detail[160];
    std::snprintf(detail, sizeof detail,
                  "no usable fix between t = %.3f and %.3f s; the pose graph carried the "
                  "LiDAR-inertial odometry",
                  *gps_seen_t_, t_fix);
    e.detail = detail;
    events_.Add(std::move(e));
  }
  gps_seen_t_ = std::max(*gps_seen_t_, t_fix);
}

void RunPipeline::FeedVelocity(const LidarScan& scan) {
  if (!options_.use_gps || !config_.gps.velocity_aiding || !graph_.aligned() || in_map_) return;
  for (const GpsMeasurement& m : pending_fixes_) {
    if (!m.v_enu || std::abs(m.t - scan.t_end) > config_.velocity_max_offset_s) continue;
    const Eigen::Vector3d v_odom =
        graph_.OdometryFromEnu() * Eigen::Vector3d(m.v_enu->x(), m.v_enu->y(), 0);
    estimator_.AddVelocity({m.t, v_odom.head<2>(), m.v_sigma_mps});
    return;
  }
}

void RunPipeline::SetStartHeight(const LidarScan& scan) {
  if (options_.use_gps && !start_height_set_) {
    // The odometry frame starts at the first IMU pose; with the ENU origin declared at the
    // start point on the road its height is the IMU's above the road.
    std::optional<double> h;
    if (options_.origin_on_road) h = ImuHeightAboveRoad(scan, T_imu_lidar_, config_.features);
    const double road = options_.origin ? options_.origin->start_road_height_m : 0.0;
    graph_.SetStartHeight(options_.origin_on_road ? road + h.value_or(0.0)
                                                  : options_.start_height_m);
    start_height_set_ = true;
  }
}

std::optional<ScanEstimate> RunPipeline::AfterEstimate(const LidarScan& scan,
                                                       std::optional<ScanEstimate> e) {
  if (!e) return e;
  if (e->status == EstimatorStatus::kRecovered) ++recoveries_;
  const SolveCounts failed_before = FailedSolves();
  if (e->frame_change) {  // re-levelled: the earlier poses move with the map
    for (StampedPose& p : odometry_) p.T_world_body = *e->frame_change * p.T_world_body;
    if (loops_) loops_->TransformOdometry(*e->frame_change);
    if (map_keyframes_) map_keyframes_->TransformOdometry(*e->frame_change);
    if (session_map_) session_map_->TransformOdometry(*e->frame_change);
    if (in_map_) in_map_->TransformOdometry(*e->frame_change);
    if (options_.use_gps) {
      graph_.TransformOdometry(*e->frame_change);
    } else {
      for (StampedPose& p : online_) p.T_world_body = *e->frame_change * p.T_world_body;
    }
    if (smoother_) smoother_->Transform(*e->frame_change);
  }
  // GPS: the odometry pose joins the graph, then every fix up to this revolution's time.
  const auto t_gps = WallClock::now();
  Eigen::Isometry3d T_out = e->state.T_world_imu;
  double track_ms = 0;
  std::optional<Eigen::Isometry3d> T_in_map;
  if (in_map_) {
    T_in_map = TrackInMap(*e, &track_ms);
  } else if (options_.use_gps) {
    T_out = FuseGps(*e);
  } else if (smoother_) {
    // Without GPS the outage smoother is the whole-drive stage; its time counts as the graph's.
    FusedRevolution r;
    if (e->fused) {
      r = std::move(*e->fused);  // its IMU steps are not needed here again
      e->fused.reset();
    } else {
      r.state = e->state;  // not fused (LiDAR-only, bootstrap): kept as it is
      r.state.t = e->t;
    }
    smoother_->Add(std::move(r));
  }
  // Loop closure: a revisit registered against the first visit ties the two in the graph.
  const auto t_loop = WallClock::now();
  if (loops_) {
    const std::optional<LoopConstraint> loop = loops_->AddRevolution(
        e->t, e->state.T_world_imu, estimator_.last_map_features(),
        e->status == EstimatorStatus::kTracking, [&](double t) { return graph_.PoseAt(t); });
    if (loop) {
      graph_.AddLoop(*loop);
      T_out = graph_.LatestPose();
    }
  }
  const auto t_map = WallClock::now();
  if (options_.write_map) AddToMap(scan, *e);
  const auto t_done = WallClock::now();
  odometry_.push_back({e->t, e->state.T_world_imu});
  if (in_map_) {
    // Online, a run in a map has a pose only where it was found.
    if (T_in_map) online_.push_back({e->t, *T_in_map});
    last_pose_ = T_in_map;
  } else {
    online_.push_back({e->t, T_out});
    last_pose_ = T_out;
  }
  WriteRows(*e, in_map_ ? 0.0 : Ms(t_gps, t_loop), Ms(t_loop, t_map), Ms(t_map, t_done), track_ms,
            SolveOutcome(*e, failed_before));
  last_ = e;
  return e;
}

Eigen::Isometry3d RunPipeline::FuseGps(const ScanEstimate& e) {
  // How far the odometry step can be trusted: a rejected registration is dead reckoning.
  graph_.AddOdometry(
      e.t, e.state.T_world_imu,
      e.status == EstimatorStatus::kRecovered            ? GpsPoseGraph::StepQuality::kRecovered
      : e.status == EstimatorStatus::kRegistrationFailed ? GpsPoseGraph::StepQuality::kFailed
      : e.status == EstimatorStatus::kDegenerate         ? GpsPoseGraph::StepQuality::kDegenerate
                                                         : GpsPoseGraph::StepQuality::kTracking,
      e.degenerate_translation_body);
  if (!gps_seen_t_) gps_seen_t_ = e.t;
  while (!pending_fixes_.empty() && pending_fixes_.front().t <= e.t) {
    CheckGpsOutage(pending_fixes_.front().t, e.t);
    graph_.AddFix(pending_fixes_.front());
    pending_fixes_.pop_front();
    SayGpsJudgedWrong();
  }
  if (graph_.aligned() && !said_aligned_ && !options_.quiet) {
    const YawAlignment& al = *graph_.alignment();
    std::fprintf(stderr, "\n%s: aligned to ENU at t = %.1f s: yaw %.2f deg (sigma %.2f)\n",
                 options_.name.c_str(), e.t, RadToDeg(al.yaw_rad), RadToDeg(al.yaw_sigma_rad));
  }
  said_aligned_ = graph_.aligned();
  return graph_.LatestPose();
}

std::optional<Eigen::Isometry3d> RunPipeline::TrackInMap(const ScanEstimate& e, double* ms) {
  while (!pending_fixes_.empty() && pending_fixes_.front().t <= e.t) {
    // A map without a georeference is in its first session's odometry frame: no prior.
    if (options_.map->georeference.georeferenced) {
      in_map_->AddFix(pending_fixes_.front());
    }
    pending_fixes_.pop_front();
  }
  return in_map_->Add(e.t, estimator_.last_map_features(), e.state.T_world_imu,
                      e.status == EstimatorStatus::kRecovered, ms);
}

void RunPipeline::SayGpsJudgedWrong() {
  if (graph_.gps_judged_wrong() == said_gps_wrong_) return;
  said_gps_wrong_ = graph_.gps_judged_wrong();
  if (options_.quiet) return;
  const RunEvent ev = graph_.Events().back();
  if (said_gps_wrong_) {
    std::fprintf(stderr, "\n%s: GPS judged wrong from t = %.1f s: %s; its positions rejected\n",
                 options_.name.c_str(), ev.t_s, ev.detail.c_str());
  } else {
    std::fprintf(stderr, "\n%s: GPS agrees again at t = %.1f s, wrong for %.1f s (%s)\n",
                 options_.name.c_str(), ev.t_s + ev.duration_s, ev.duration_s, ev.detail.c_str());
  }
}

RunPipeline::SolveCounts RunPipeline::FailedSolves() const {
  return {graph_.failed_solves(), smoother_ ? smoother_->failed_solves() : 0};
}

std::string RunPipeline::SolveOutcome(const ScanEstimate& e, const SolveCounts& before) {
  const SolveCounts now = FailedSolves();
  std::string failed;
  auto add = [&failed](const char* name) {
    if (!failed.empty()) failed += '+';
    failed += name;
  };
  if (!e.window_solved) {
    add("window");
    ++failed_window_solves_;
  }
  if (now.gps > before.gps) add("gps");
  if (now.smoother > before.smoother) add("smoother");
  return failed.empty() ? "ok" : failed;
}

void RunPipeline::AddToMap(const LidarScan& scan, double t, const Eigen::Isometry3d& T_world_imu) {
  if (estimator_.last_motion() && map_keyframes_->Take(t, T_world_imu)) {
    map_->Add(t, scan, *estimator_.last_motion());
  }
}

void RunPipeline::WriteRows(const ScanEstimate& e, double gps_ms, double loop_ms, double map_ms,
                            double track_ms, const std::string& solve) {
  const double total_ms = e.total_ms + gps_ms + loop_ms + map_ms + track_ms;
  std::fprintf(timing_, "%.6f,%.3f\n", e.t, total_ms);
  ms_.push_back(total_ms);
  const char* loop = loops_ ? LoopOutcomeName(loops_->last_outcome()) : "off";
  const StatusRow row{e, gps_ms, loop_ms, map_ms, graph_.aligned(), loop, solve};
  std::fputs(StatusLine(row).c_str(), status_);
}

void RunPipeline::CloseTables() {
  for (FILE** f : {&timing_, &status_}) {
    const bool ok = std::ferror(*f) == 0;
    const bool closed = std::fclose(*f) == 0;
    *f = nullptr;
    if (!closed || !ok) throw std::runtime_error("write failed in " + run_.target());
  }
}

PipelineSummary RunPipeline::Finish() {
  CloseTables();
  TakeEstimatorEvents(true);
  if (options_.use_gps && last_ && !in_map_) CheckGpsOutage(last_->t, last_->t);  // to the end
  if (odometry_.empty()) throw std::runtime_error("the estimator never initialised");
  PipelineSummary summary;
  // The final poses: the whole drive re-optimised with every accepted fix.
  Trajectory final_poses = odometry_;
  const SolveCounts failed_before = FailedSolves();
  if (smoother_) {
    smoother_->Finish();
    if (smoother_->failed_solves() > failed_before.smoother) {
      std::fprintf(stderr,
                   "%s: warning: the last outage's solve failed; it keeps the window's "
                   "estimate\n",
                   options_.name.c_str());
    }
    final_poses = smoother_->poses();
    summary.outages_smoothed = smoother_->outages_solved();
    summary.smoother_ms = smoother_->solve_ms();
  }
  if (in_map_) {
    final_poses = FinishInMap(&summary);
  } else if (options_.use_gps) {
    if (!graph_.Finish()) {
      std::fprintf(stderr,
                   "%s: warning: the final GPS pose-graph optimisation failed; "
                   "trajectory.tum keeps the online poses\n",
                   options_.name.c_str());
    }
    if (graph_.aligned()) {
      final_poses = graph_.Poses();
    } else {
      std::fprintf(stderr,
                   "%s: warning: the GPS never pinned the heading (too short or too few "
                   "fixes); trajectory.tum is in the odometry frame, not ENU\n",
                   options_.name.c_str());
    }
    WriteGpsOutputs(final_poses);
    summary.gps_fixes = gps_fixes_;
    summary.gps_used = graph_.accepted();
    summary.gps_rejected = graph_.rejected();
    summary.gps_aligned = graph_.aligned();
    for (const RunEvent& ev : graph_.Events()) events_.Add(ev);
  }
  // Every stage has reported by now (the GPS graph's judgements last).
  WriteTextOrThrow(run_.Path("events.csv"), EventsCsv(events_.Events()));
  summary.events = events_.Events();
  std::stable_sort(summary.events.begin(), summary.events.end(),
                   [](const RunEvent& a, const RunEvent& b) { return a.t_s < b.t_s; });
  summary.event_counts = events_.CountByKind();
  WriteTum(run_.Path("trajectory.tum"), final_poses);
  WriteTum(run_.Path("trajectory_online.tum"), online_);
  if (options_.use_gps || in_map_) WriteTum(run_.Path("trajectory_odometry.tum"), odometry_);
  if (options_.write_map) WriteMap(final_poses);
  summary.extended_map = extended_map_;
  summary.extension = extension_;
  summary.revolutions = static_cast<int>(ms_.size());
  std::vector<double> ms = ms_;
  std::sort(ms.begin(), ms.end());
  summary.median_ms = ms[(ms.size() - 1) / 2];
  summary.p99_ms = ms[std::min(ms.size() - 1, static_cast<size_t>(0.99 * ms.size()))];
  summary.final_poses = final_poses.size();
  summary.recoveries = recoveries_;
  const SolveCounts failed = FailedSolves();
  summary.failed_solves = failed_window_solves_ + failed.gps + failed.smoother;
  if (loops_) summary.loops = loops_->stats();
  return summary;
}

// map.pcd from the stored revolutions placed with the final poses.
void RunPipeline::AddToMap(const LidarScan& scan, const ScanEstimate& e) {
  AddToMap(scan, e.t, e.state.T_world_imu);
  if (!session_map_) return;  // a run in a saved map
  session_map_->AddRevolution(
      e.t, e.state.T_world_imu, estimator_.last_map_features(),
      e.status == EstimatorStatus::kTracking || e.status == EstimatorStatus::kDegenerate);
}

}  // namespace galio
