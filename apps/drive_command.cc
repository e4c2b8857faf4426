#include "apps/drive_command.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "apps/config_loading.h"
#include "apps/option_checks.h"
#include "apps/progress_bar.h"
#include "apps/stop_signal.h"
#include "closed_loop/closed_loop_run.h"

namespace galio {
namespace {

struct DriveOptions {
  std::string scene = "industrial";
  uint64_t seed = 1;
  double duration_s = 0;
  std::string out_dir, record_dir;
  std::string config_file;
  std::vector<std::string> sets;
  bool overwrite = false;
  bool no_map = false;
  bool quiet = false;
  bool print_config = false;
  int threads = 0;
};

void PrintSummary(const DriveOptions& o, const DriveSummary& s) {
  std::printf("run: %s (drive.json, controller.csv, truth.tum and the estimate's files)\n",
              o.out_dir.c_str());
  if (!o.record_dir.empty()) std::printf("recording: %s\n", o.record_dir.c_str());
  std::printf("drive: %s; %.0f %% of the route\n",
              s.completed ? "completed" : ("ended: " + s.ended_because).c_str(),
              100.0 * s.route_fraction);
  if (s.safe_stop) {
    std::printf("safe stop at t = %.2f s: %s\n", s.safe_stop_t, s.safe_stop_reason.c_str());
  }
  std::printf("cross-track error of the true car: mean %.3f m, max %.3f m\n", s.cross_track_mean_m,
              s.cross_track_max_m);
  std::printf("localisation the controller got, against the truth: mean %.3f m, max %.3f m\n",
              s.localization_mean_m, s.localization_max_m);
  std::printf(
      "estimator: %d revolutions (%d skipped), %.1f / %.1f ms median / p99; simulated %.1f s in "
      "%.1f s: %.1fx real time\n",
      s.revolutions, s.skipped_revolutions, s.median_ms, s.p99_ms, s.simulated_s, s.wall_s,
      s.simulated_s / std::max(1e-9, s.wall_s));
}

void Run(const DriveOptions& o) {
  DriveRequest request;
  ParamSet params = ParamSet::Of(&request.config);
  LoadParams(o.config_file, o.sets, &params);
  if (o.print_config) {
    std::cout << params.Describe();
    return;
  }
  if (o.out_dir.empty()) throw ConfigError("--out RUN is required");
  request.scene = o.scene;
  request.seed = o.seed;
  request.duration_s = o.duration_s;
  request.out_dir = o.out_dir;
  request.record_dir = o.record_dir;
  request.overwrite = o.overwrite;
  request.write_map = !o.no_map;
  request.quiet = o.quiet;
  request.threads = o.threads > 0
                        ? o.threads
                        : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ProgressBar bar("drive " + o.scene, !o.quiet);
  const DriveSummary s = RunClosedLoop(request, [&](double f) { bar.Update("drive", f); });
  bar.Finish();
  if (!o.quiet) PrintSummary(o, s);
}

}  // namespace

void AddDriveCommand(CLI::App* app) {
  auto options = std::make_shared<DriveOptions>();
  CLI::App* cmd = app->add_subcommand(
      "drive", "Closed loop: simulate a drive in which the car steers on galio's estimate");
  cmd->add_option("--scene", options->scene,
                  "industrial | harbor | block | path to a scene YAML file")
      ->capture_default_str();
  cmd->add_option("--seed", options->seed, "random seed (scene details and sensor noise)")
      ->capture_default_str();
  cmd->add_option("--duration", options->duration_s,
                  "simulated seconds; the whole route when omitted")
      ->check(FiniteNonNegative());
  cmd->add_option("--out", options->out_dir, "output run folder");
  cmd->add_option("--record", options->record_dir,
                  "also write the drive as a dataset (replays with galio estimate)");
  cmd->add_option("--config", options->config_file,
                  "YAML file of parameters (sim.*, estimator.*, closed_loop.*)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", options->sets, "override a parameter: key=value (repeatable)");
  cmd->add_option("--threads", options->threads,
                  "ray-casting threads (default: all cores); the drive is identical for any count")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--overwrite", options->overwrite, "replace RUN (and the recording) if they exist");
  cmd->add_flag("--no-map", options->no_map, "do not build map.pcd");
  cmd->add_flag("--quiet", options->quiet, "no progress bar, messages or summary");
  cmd->add_flag("--print-config", options->print_config,
                "print every parameter with its value, unit and range, then exit");
  cmd->callback([options] {
    const InterruptOnSignal interrupt;
    Run(*options);
  });
}

}  // namespace galio
