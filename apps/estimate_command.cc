#include "apps/estimate_command.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include "apps/config_loading.h"
#include "apps/progress_bar.h"
#include "drivers/dataset/dataset_reader.h"
#include "drivers/files/staged_directory.h"
#include "drivers/files/tum_io.h"
#include "estimator/estimator.h"

namespace galio {
namespace {

struct EstimateOptions {
  std::string dataset;
  std::string out_dir;
  std::string config_file;
  std::vector<std::string> sets;
  bool no_gps = false;
  bool no_imu = false;
  bool overwrite = false;
  bool print_config = false;
  double duration_s = 0;
};

FILE* OpenOrThrow(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  return f;
}

void Run(const EstimateOptions& o) {
  EstimatorConfig config;
  ParamSet params = ParamSet::Of(&config);
  LoadParams(o.config_file, o.sets, &params);
  if (o.no_imu) config.use_imu = false;
  if (o.print_config) {
    std::printf("%s", params.Describe().c_str());
    return;
  }
  if (o.dataset.empty()) throw ConfigError("DATASET is required");
  if (o.out_dir.empty()) throw ConfigError("--out RUN is required");
  if (!o.no_gps) {
    throw ConfigError(
        "GPS fusion is not part of this build yet; run LiDAR-inertial odometry with --no-gps");
  }
  const DatasetReader dataset(o.dataset);
  StagedDirectory run(o.out_dir, o.overwrite);
  Estimator estimator(config, dataset.info().T_imu_lidar);

  Trajectory trajectory;
  FILE* timing = OpenOrThrow(run.Path("timing.csv"));
  std::fprintf(timing, "t,milliseconds\n");
  FILE* status = OpenOrThrow(run.Path("status.csv"));
  std::fprintf(status, "t,status,edges,surfaces,ground,correspondences,frontend_ms,"
                       "registration_ms,window_ms,bgx,bgy,bgz,bax,bay,baz\n");
  ProgressBar bar("estimate");
  const std::vector<ImuSample>& imu = dataset.imu();
  size_t next_imu = 0;
  size_t n = dataset.scans().size();
  if (o.duration_s > 0) {
    while (n > 0 && dataset.scans()[n - 1].t_end > dataset.scans().front().t_start + o.duration_s) --n;
  }
  for (size_t i = 0; i < n; ++i) {
    const LidarScan scan = dataset.LoadScan(i);
    // The IMU up to (and one sample past) the scan's last firing.
    while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t < scan.t_end)) {
      estimator.AddImu(imu[next_imu++]);
    }
    const std::optional<ScanEstimate> e = estimator.AddScan(scan);
    bar.Update("scans", static_cast<double>(i + 1) / n);
    if (!e) continue;
    trajectory.push_back({e->t, e->state.T_world_imu});
    std::fprintf(timing, "%.6f,%.3f\n", e->t, e->total_ms);
    const Eigen::Vector3d& bg = e->state.gyro_bias;
    const Eigen::Vector3d& ba = e->state.accel_bias;
    std::fprintf(status, "%.6f,%s,%d,%d,%d,%d,%.3f,%.3f,%.3f,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f\n",
                 e->t, EstimatorStatusName(e->status), e->edges, e->surfaces, e->ground,
                 e->correspondences, e->frontend_ms, e->registration_ms, e->window_ms, bg.x(),
                 bg.y(), bg.z(), ba.x(), ba.y(), ba.z());
  }
  bar.Finish();
  for (FILE** f : {&timing, &status}) {
    const bool ok = std::ferror(*f) == 0;
    if (std::fclose(*f) != 0 || !ok) throw std::runtime_error("write failed in " + o.out_dir);
  }
  if (trajectory.empty()) throw std::runtime_error("the estimator never initialised");
  WriteTum(run.Path("trajectory.tum"), trajectory);
  run.Commit();
  std::printf("trajectory: %s/trajectory.tum (%zu poses of %zu revolutions)\n",
              o.out_dir.c_str(), trajectory.size(), n);
}

}  // namespace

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
  cmd->callback([options] { Run(*options); });
}

}  // namespace galio
