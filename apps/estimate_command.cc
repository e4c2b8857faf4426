#include "apps/estimate_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "apps/config_loading.h"
#include "apps/progress_bar.h"
#include "drivers/dataset/dataset_reader.h"
#include "drivers/files/staged_directory.h"
#include "drivers/files/tum_io.h"
#include "apps/gps_input.h"
#include "drivers/files/map_io.h"
#include "estimator/estimator.h"
#include "estimator/frontend/voxel_filter.h"
#include "estimator/geodesy/local_enu.h"
#include "estimator/gnss/gps_pose_graph.h"
#include "estimator/mapping/map_builder.h"

namespace galio {
namespace {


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

// gps.csv (every usable fix, its verdict), origin.yaml, trajectory_wgs84.csv.
void WriteGpsOutputs(const StagedDirectory& run, const GpsInput& gps, const GpsPoseGraph& graph,
                     const Trajectory& final_poses) {
  std::string csv = "t,east,north,up,sigma_h,sigma_v,verdict,chi2\n";
  char line[256];
  for (const FixRecord& f : graph.fixes()) {
    const GpsMeasurement& m = f.measurement;
    std::snprintf(line, sizeof line, "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%s,%.3f\n", m.t, m.p_enu.x(),
                  m.p_enu.y(), m.p_enu.z(), m.sigma_m.x(), m.sigma_m.z(), FixVerdictName(f.verdict),
                  f.chi2);
    csv += line;
  }
  WriteText(run.Path("gps.csv"), csv);
  WriteOriginYaml(run.Path(kMapOriginFile), gps.origin.latitude, gps.origin.longitude,
                  gps.origin.altitude);
  if (!graph.aligned()) return;
  const LocalEnu enu(gps.origin.latitude, gps.origin.longitude, gps.origin.altitude);
  std::string wgs = "t,latitude,longitude,height\n";
  for (const StampedPose& p : final_poses) {
    const Eigen::Vector3d g = enu.ToGeodetic(p.T_world_body.translation());
    std::snprintf(line, sizeof line, "%.6f,%.9f,%.9f,%.4f\n", p.t, g.x(), g.y(), g.z());
    wgs += line;
  }
  WriteText(run.Path("trajectory_wgs84.csv"), wgs);
}

// map.pcd from the stored revolutions placed with the final poses.
void WriteRunMap(const StagedDirectory& run, const MapBuilder& builder, const Trajectory& poses) {
  size_t k = 0;
  const MapCloud map = builder.Build([&](double t) -> std::optional<Eigen::Isometry3d> {
    while (k < poses.size() && poses[k].t < t - 1e-6) ++k;
    if (k < poses.size() && std::abs(poses[k].t - t) < 1e-6) return poses[k].T_world_body;
    return std::nullopt;
  });
  WriteMapPcd(run.Path("map.pcd"), map);
}

}  // namespace

EstimateSummary RunEstimate(const EstimateOptions& o) {
  const auto wall_start = std::chrono::steady_clock::now();
  EstimateSummary summary;
  EstimatorConfig config;
  ParamSet params = ParamSet::Of(&config);
  LoadParams(o.config_file, o.sets, &params);
  if (o.no_imu) config.use_imu = false;
  if (o.print_config) {
    std::printf("%s", params.Describe().c_str());
    return summary;
  }
  if (o.dataset.empty()) throw ConfigError("DATASET is required");
  if (o.out_dir.empty()) throw ConfigError("--out RUN is required");
  const DatasetReader dataset(o.dataset);
  const bool use_gps = !o.no_gps;
  std::optional<GpsInput> gps;
  if (use_gps) gps = ReadGpsInput(dataset, config.gps.noise);
  StagedDirectory run(o.out_dir, o.overwrite);
  Estimator estimator(config, dataset.info().T_imu_lidar);
  GpsPoseGraph graph(config.gps, dataset.info().gnss_lever_arm_m);
  MapBuilder map_builder(config.map_output);
  const Eigen::Vector3d lidar_in_imu = dataset.info().T_imu_lidar.translation();
  VoxelDownsampler thinning(0.5 * config.map_output.scan_voxel_size_m);
  std::vector<Eigen::Vector3f> positions;
  std::vector<int32_t> chosen;
  LidarScan map_input;

  Trajectory odometry, online;
  FILE* timing = OpenOrThrow(run.Path("timing.csv"));
  std::fprintf(timing, "t,milliseconds\n");
  FILE* status = OpenOrThrow(run.Path("status.csv"));
  std::fprintf(status, "t,status,edges,surfaces,ground,correspondences,frontend_ms,"
                       "registration_ms,window_ms,gps_ms,map_ms,gps_aligned,bgx,bgy,bgz,bax,bay,"
                       "baz\n");
  ProgressBar bar("estimate", !o.quiet);
  std::vector<double> ms;
  const std::vector<ImuSample>& imu = dataset.imu();
  size_t next_imu = 0, next_fix = 0;
  size_t n = dataset.scans().size();
  if (o.duration_s > 0) {
    while (n > 0 && dataset.scans()[n - 1].t_end > dataset.scans().front().t_start + o.duration_s) --n;
  }
  bool said_aligned = false, start_height_set = false;
  for (size_t i = 0; i < n; ++i) {
    LidarScan scan = dataset.LoadScan(i);
    // The IMU up to (and one sample past) the scan's last firing.
    while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t < scan.t_end)) {
      estimator.AddImu(imu[next_imu++]);
    }
    if (use_gps && !start_height_set) {
      // The odometry frame starts at the first IMU pose; with the ENU origin declared at the
      // start point on the road its height is the IMU's above the road.
      const std::optional<double> h =
          ImuHeightAboveRoad(scan, dataset.info().T_imu_lidar, config.features);
      graph.SetStartHeight(gps->origin_from_dataset && h ? *h : 0.0);
      start_height_set = true;
    }
    const std::optional<ScanEstimate> e = estimator.AddScan(scan);
    bar.Update("scans", static_cast<double>(i + 1) / n);
    if (!e) continue;
    if (e->frame_change) {  // re-levelled: the earlier poses move with the map
      for (StampedPose& p : odometry) p.T_world_body = *e->frame_change * p.T_world_body;
      if (use_gps) graph.TransformOdometry(*e->frame_change);
      if (!use_gps) {
        for (StampedPose& p : online) p.T_world_body = *e->frame_change * p.T_world_body;
      }
    }
    // GPS: the odometry pose joins the graph, then every fix up to this revolution's time.
    const auto t_gps = std::chrono::steady_clock::now();
    Eigen::Isometry3d T_out = e->state.T_world_imu;
    if (use_gps) {
      graph.AddOdometry(e->t, e->state.T_world_imu);
      while (next_fix < gps->measurements.size() && gps->measurements[next_fix].t <= e->t) {
        graph.AddFix(gps->measurements[next_fix++]);
      }
      T_out = graph.LatestPose();
      if (graph.aligned() && !said_aligned && !o.quiet) {
        const YawAlignment& al = *graph.alignment();
        std::fprintf(stderr, "\nestimate: aligned to ENU at t = %.1f s: yaw %.2f deg (sigma %.2f)\n",
                     e->t, al.yaw_rad * 180 / M_PI, al.yaw_sigma_rad * 180 / M_PI);
      }
      said_aligned = graph.aligned();
    }
    const auto t_map = std::chrono::steady_clock::now();
    if (o.write_map) {
      // Thin the revolution to the map builder's resolution before de-skewing: the map keeps
      // one point per scan voxel anyway, and de-skewing is the costly part.
      map_input.t_start = scan.t_start;
      map_input.t_end = scan.t_end;
      positions.clear();
      for (const LidarPoint& p : scan.points) positions.emplace_back(p.x, p.y, p.z);
      thinning.Downsample(positions, &chosen);
      map_input.points.clear();
      for (int32_t k : chosen) map_input.points.push_back(scan.points[k]);
      if (estimator.DeskewLastScan(&map_input)) map_builder.AddScan(e->t, map_input, lidar_in_imu);
    }
    const auto t_done = std::chrono::steady_clock::now();
    const double gps_ms = std::chrono::duration<double, std::milli>(t_map - t_gps).count();
    const double map_ms = std::chrono::duration<double, std::milli>(t_done - t_map).count();
    const double total_ms = e->total_ms + gps_ms + map_ms;

    odometry.push_back({e->t, e->state.T_world_imu});
    online.push_back({e->t, T_out});
    std::fprintf(timing, "%.6f,%.3f\n", e->t, total_ms);
    ms.push_back(total_ms);
    const Eigen::Vector3d& bg = e->state.gyro_bias;
    const Eigen::Vector3d& ba = e->state.accel_bias;
    std::fprintf(status,
                 "%.6f,%s,%d,%d,%d,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f\n",
                 e->t, EstimatorStatusName(e->status), e->edges, e->surfaces, e->ground,
                 e->correspondences, e->frontend_ms, e->registration_ms, e->window_ms, gps_ms,
                 map_ms, graph.aligned() ? 1 : 0, bg.x(), bg.y(), bg.z(), ba.x(), ba.y(), ba.z());
  }
  bar.Finish();
  for (FILE** f : {&timing, &status}) {
    const bool ok = std::ferror(*f) == 0;
    if (std::fclose(*f) != 0 || !ok) throw std::runtime_error("write failed in " + o.out_dir);
  }
  if (odometry.empty()) throw std::runtime_error("the estimator never initialised");

  // The final poses: the whole drive re-optimised with every accepted fix.
  Trajectory final_poses = odometry;
  if (use_gps) {
    graph.Finish();
    if (graph.aligned()) {
      final_poses = graph.Poses();
    } else {
      std::fprintf(stderr,
                   "estimate: warning: the GPS never pinned the heading (too short or too few "
                   "fixes); trajectory.tum is in the odometry frame, not ENU\n");
    }
    WriteGpsOutputs(run, *gps, graph, final_poses);
    summary.gps_fixes = static_cast<int>(gps->measurements.size());
    summary.gps_used = graph.accepted();
    summary.gps_rejected = graph.rejected();
    summary.gps_aligned = graph.aligned();
  }
  WriteTum(run.Path("trajectory.tum"), final_poses);
  WriteTum(run.Path("trajectory_online.tum"), online);
  if (use_gps) WriteTum(run.Path("trajectory_odometry.tum"), odometry);
  if (o.write_map) WriteRunMap(run, map_builder, final_poses);
  run.Commit();
  if (!o.quiet) {
    std::printf("trajectory: %s/trajectory.tum (%zu poses of %zu revolutions)\n",
                o.out_dir.c_str(), final_poses.size(), n);
    if (use_gps) {
      std::printf("gps: %d fixes, %d used, %d rejected%s\n", summary.gps_fixes, summary.gps_used,
                  summary.gps_rejected, graph.aligned() ? "" : " (never aligned)");
    }
  }
  summary.revolutions = static_cast<int>(ms.size());
  std::sort(ms.begin(), ms.end());
  summary.median_ms = ms[(ms.size() - 1) / 2];
  summary.p99_ms = ms[std::min(ms.size() - 1, static_cast<size_t>(0.99 * ms.size()))];
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

void AddEstimateCommand(CLI::App* app) {
  auto options = std::make_shared<EstimateOptions>();
  CLI::App* cmd = app->add_subcommand("estimate", "Run the estimator on a dataset");
  cmd->add_option("dataset", options->dataset, "dataset folder (galio simulate writes them)");
  cmd->add_option("--out", options->out_dir, "output run folder");
  cmd->add_option("--config", options->config_file, "YAML file of estimator parameters")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", options->sets, "override a parameter: key=value (repeatable)");
  cmd->add_flag("--no-gps", options->no_gps, "LiDAR-inertial odometry only, no GPS");
  cmd->add_flag("--no-imu", options->no_imu, "LiDAR-only odometry (same as --set use_imu=false)");
  cmd->add_option("--duration", options->duration_s,
                  "process only the first SECONDS of the dataset (default: all)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--overwrite", options->overwrite, "replace RUN if it exists");
  cmd->add_flag("--print-config", options->print_config,
                "print every parameter with its value, unit and range, then exit");
  cmd->callback([options] { RunEstimate(*options); });
}

}  // namespace galio
