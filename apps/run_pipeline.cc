#include "apps/run_pipeline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "apps/gps_input.h"
#include "drivers/files/map_io.h"
#include "drivers/files/tum_io.h"

namespace galio {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

FILE* OpenOrThrow(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  return f;
}

// Inside the staging folder, which is moved into place whole only when the run succeeds.
void WriteText(const std::string& path, const std::string& text) {
  FILE* f = OpenOrThrow(path);
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("write failed: '" + path + "'");
}

}  // namespace

RunPipeline::RunPipeline(const EstimatorConfig& config, const Eigen::Isometry3d& T_imu_lidar,
                         const Eigen::Vector3d& gnss_lever_arm_m, const PipelineOptions& options,
                         const StagedDirectory& run)
    : config_(config),
      T_imu_lidar_(T_imu_lidar),
      options_(options),
      run_(run),
      estimator_(config, T_imu_lidar),
      graph_(config.gps, gnss_lever_arm_m) {
  if (options.write_map) {
    map_.emplace(config.map_output, T_imu_lidar);
    map_keyframes_.emplace(config.map_output.keyframes);
  }
  if (options.use_gps && config.loop.enabled) loops_.emplace(config.loop);
  if (!options.use_gps && config.smoother.enabled) {
    smoother_.emplace(config.smoother, config.window.lateral_velocity_sigma_mps,
                      config.window.rear_axle_in_imu_m);
  }
  if (options.origin) {
    origin_ = options.origin;
    enu_.emplace(origin_->latitude, origin_->longitude, origin_->altitude);
  }
  timing_ = OpenOrThrow(run.Path("timing.csv"));
  std::fprintf(timing_, "t,milliseconds\n");
  status_ = OpenOrThrow(run.Path("status.csv"));
  std::fprintf(status_, "t,status,edges,surfaces,ground,correspondences,frontend_ms,"
                        "registration_ms,window_ms,gps_ms,map_ms,gps_aligned,bgx,bgy,bgz,bax,bay,"
                        "baz,relevel_deg,loop_ms,loop,offset_x,offset_y,offset_z,weakest_sigma_m,moving\n");
}

RunPipeline::~RunPipeline() {
  if (timing_) std::fclose(timing_);
  if (status_) std::fclose(status_);
}

void RunPipeline::AddFix(const GnssFix& fix) {
  if (!options_.use_gps || fix.mode < 2) return;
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
  return AfterEstimate(scan, estimator_.AddScan(scan));
}

std::optional<ScanEstimate> RunPipeline::AddScan(const LidarScan& scan, const ScanFeatures& features,
                                                 double frontend_ms) {
  SetStartHeight(scan);
  return AfterEstimate(scan, estimator_.AddScan(scan, features, frontend_ms));
}

void RunPipeline::SetStartHeight(const LidarScan& scan) {
  if (options_.use_gps && !start_height_set_) {
    // The odometry frame starts at the first IMU pose; with the ENU origin declared at the
    // start point on the road its height is the IMU's above the road.
    std::optional<double> h;
    if (options_.origin_on_road) h = ImuHeightAboveRoad(scan, T_imu_lidar_, config_.features);
    graph_.SetStartHeight(options_.origin_on_road ? h.value_or(0.0) : options_.start_height_m);
    start_height_set_ = true;
  }
}

std::optional<ScanEstimate> RunPipeline::AfterEstimate(const LidarScan& scan,
                                                       std::optional<ScanEstimate> e) {
  if (!e) return e;
  if (e->status == EstimatorStatus::kRecovered) ++recoveries_;
  if (e->frame_change) {  // re-levelled: the earlier poses move with the map
    for (StampedPose& p : odometry_) p.T_world_body = *e->frame_change * p.T_world_body;
    if (loops_) loops_->TransformOdometry(*e->frame_change);
    if (map_keyframes_) map_keyframes_->TransformOdometry(*e->frame_change);
    if (options_.use_gps) {
      graph_.TransformOdometry(*e->frame_change);
    } else {
      for (StampedPose& p : online_) p.T_world_body = *e->frame_change * p.T_world_body;
    }
    if (smoother_) smoother_->Transform(*e->frame_change);
  }
  // GPS: the odometry pose joins the graph, then every fix up to this revolution's time.
  const auto t_gps = Clock::now();
  Eigen::Isometry3d T_out = e->state.T_world_imu;
  if (options_.use_gps) {
    // How far the odometry step can be trusted: a rejected registration is dead reckoning.
    graph_.AddOdometry(e->t, e->state.T_world_imu,
                       e->status == EstimatorStatus::kRecovered ? GpsPoseGraph::StepQuality::kRecovered
                       : e->status == EstimatorStatus::kRegistrationFailed
                           ? GpsPoseGraph::StepQuality::kFailed
                       : e->status == EstimatorStatus::kDegenerate
                           ? GpsPoseGraph::StepQuality::kDegenerate
                           : GpsPoseGraph::StepQuality::kTracking,
                       e->degenerate_translation_body);
    while (!pending_fixes_.empty() && pending_fixes_.front().t <= e->t) {
      graph_.AddFix(pending_fixes_.front());
      pending_fixes_.pop_front();
    }
    T_out = graph_.LatestPose();
    if (graph_.aligned() && !said_aligned_ && !options_.quiet) {
      const YawAlignment& al = *graph_.alignment();
      std::fprintf(stderr, "\n%s: aligned to ENU at t = %.1f s: yaw %.2f deg (sigma %.2f)\n",
                   options_.name.c_str(), e->t, al.yaw_rad * 180 / M_PI,
                   al.yaw_sigma_rad * 180 / M_PI);
    }
    said_aligned_ = graph_.aligned();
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
  const auto t_loop = Clock::now();
  if (loops_) {
    const std::optional<LoopConstraint> loop = loops_->AddRevolution(
        e->t, e->state.T_world_imu, estimator_.last_map_features(),
        e->status == EstimatorStatus::kTracking, [&](double t) { return graph_.PoseAt(t); });
    if (loop) {
      graph_.AddLoop(*loop);
      T_out = graph_.LatestPose();
    }
  }
  const auto t_map = Clock::now();
  if (options_.write_map) AddToMap(scan, e->t, e->state.T_world_imu);
  const auto t_done = Clock::now();
  odometry_.push_back({e->t, e->state.T_world_imu});
  online_.push_back({e->t, T_out});
  WriteRows(*e, Ms(t_gps, t_loop), Ms(t_loop, t_map), Ms(t_map, t_done));
  last_ = e;
  last_pose_ = T_out;
  return e;
}

void RunPipeline::AddToMap(const LidarScan& scan, double t, const Eigen::Isometry3d& T_world_imu) {
  if (estimator_.last_motion() && map_keyframes_->Take(t, T_world_imu)) {
    map_->Add(t, scan, *estimator_.last_motion());
  }
}

void RunPipeline::WriteRows(const ScanEstimate& e, double gps_ms, double loop_ms,
                            double map_ms) {
  const double total_ms = e.total_ms + gps_ms + loop_ms + map_ms;
  std::fprintf(timing_, "%.6f,%.3f\n", e.t, total_ms);
  ms_.push_back(total_ms);
  const Eigen::Vector3d& bg = e.state.gyro_bias;
  const Eigen::Vector3d& ba = e.state.accel_bias;
  std::fprintf(status_,
               "%.6f,%s,%d,%d,%d,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%.3f,"
               "%.3f,%s,%.4f,%.4f,%.4f,%.4g,%d\n",
               e.t, EstimatorStatusName(e.status), e.edges, e.surfaces, e.ground,
               e.correspondences, e.frontend_ms, e.registration_ms, e.window_ms, gps_ms, map_ms,
               graph_.aligned() ? 1 : 0, bg.x(), bg.y(), bg.z(), ba.x(), ba.y(), ba.z(), e.relevelled_deg,
               loop_ms, loops_ ? LoopOutcomeName(loops_->last_outcome()) : "off",
               e.registration_offset_body.x(), e.registration_offset_body.y(),
               e.registration_offset_body.z(), e.weakest_sigma_m, e.moving);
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
  if (odometry_.empty()) throw std::runtime_error("the estimator never initialised");
  PipelineSummary summary;
  // The final poses: the whole drive re-optimised with every accepted fix.
  Trajectory final_poses = odometry_;
  if (smoother_) {
    smoother_->Finish();
    final_poses = smoother_->poses();
    summary.outages_smoothed = smoother_->outages_solved();
    summary.smoother_ms = smoother_->solve_ms();
  }
  if (options_.use_gps) {
    graph_.Finish();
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
  }
  WriteTum(run_.Path("trajectory.tum"), final_poses);
  WriteTum(run_.Path("trajectory_online.tum"), online_);
  if (options_.use_gps) WriteTum(run_.Path("trajectory_odometry.tum"), odometry_);
  if (options_.write_map) WriteMap(final_poses);
  summary.revolutions = static_cast<int>(ms_.size());
  std::vector<double> ms = ms_;
  std::sort(ms.begin(), ms.end());
  summary.median_ms = ms[(ms.size() - 1) / 2];
  summary.p99_ms = ms[std::min(ms.size() - 1, static_cast<size_t>(0.99 * ms.size()))];
  summary.final_poses = final_poses.size();
  summary.recoveries = recoveries_;
  if (loops_) summary.loops = loops_->stats();
  return summary;
}

// gps.csv (every usable fix, its verdict), origin.yaml, trajectory_wgs84.csv.
void RunPipeline::WriteGpsOutputs(const Trajectory& final_poses) const {
  std::string csv = "t,east,north,up,sigma_h,sigma_v,verdict,chi2\n";
  char line[256];
  for (const FixRecord& f : graph_.fixes()) {
    const GpsMeasurement& m = f.measurement;
    std::snprintf(line, sizeof line, "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%s,%.3f\n", m.t, m.p_enu.x(),
                  m.p_enu.y(), m.p_enu.z(), m.sigma_m.x(), m.sigma_m.z(), FixVerdictName(f.verdict),
                  f.chi2);
    csv += line;
  }
  WriteText(run_.Path("gps.csv"), csv);
  if (!origin_) return;  // no fix ever came (a silent receiver)
  WriteOriginYaml(run_.Path(kMapOriginFile), origin_->latitude, origin_->longitude,
                  origin_->altitude);
  if (!graph_.aligned()) return;
  std::string wgs = "t,latitude,longitude,height\n";
  for (const StampedPose& p : final_poses) {
    const Eigen::Vector3d g = enu_->ToGeodetic(p.T_world_body.translation());
    std::snprintf(line, sizeof line, "%.6f,%.9f,%.9f,%.4f\n", p.t, g.x(), g.y(), g.z());
    wgs += line;
  }
  WriteText(run_.Path("trajectory_wgs84.csv"), wgs);
  // loops.csv: every accepted loop closure, the relative pose it measured (IMU at t_a to IMU
  // at t_b, in t_a's frame) and how far it moved the guess.
  std::string loops = "t_a,t_b,x,y,z,qx,qy,qz,qw,correction_m\n";
  for (const LoopConstraint& c : graph_.Loops()) {
    const Eigen::Quaterniond q(c.T_a_b.rotation());
    const Eigen::Vector3d& p = c.T_a_b.translation();
    std::snprintf(line, sizeof line, "%.6f,%.6f,%.4f,%.4f,%.4f,%.7f,%.7f,%.7f,%.7f,%.4f\n",
                  c.t_a, c.t_b, p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w(), c.correction_m);
    loops += line;
  }
  WriteText(run_.Path("loops.csv"), loops);
}

// map.pcd from the stored revolutions placed with the final poses.
void RunPipeline::WriteMap(const Trajectory& poses) {
  size_t k = 0;
  const MapCloud map = map_->Finish().Build([&](double t) -> std::optional<Eigen::Isometry3d> {
    while (k < poses.size() && poses[k].t < t - 1e-6) ++k;
    if (k < poses.size() && std::abs(poses[k].t - t) < 1e-6) return poses[k].T_world_body;
    return std::nullopt;
  });
  WriteMapPcd(run_.Path("map.pcd"), map);
}

}  // namespace galio
