#include "apps/run_command.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "apps/estimate_command.h"
#include "apps/gps_input.h"
#include "apps/input_boundary.h"
#include "apps/option_checks.h"
#include "apps/run_config.h"
#include "apps/run_dataset.h"
#include "apps/run_evaluation.h"
#include "apps/run_figures.h"
#include "apps/run_scene_render.h"
#include "apps/stop_signal.h"
#include "common/local_enu.h"
#include "common/run_event_text.h"
#include "common/stop_request.h"
#include "common/stopwatch.h"
#include "drivers/dataset/dataset_reader.h"
#include "drivers/files/staged_directory.h"
#include "drivers/files/tum_io.h"
#include "evaluation/reference_frames.h"
#include "report/report_writer.h"

namespace galio {
namespace {

// Shorter drives leave too few GPS fixes and revolutions to initialise, align and evaluate.
constexpr double kMinDurationS = 5.0;
constexpr double kSegmentM = 100.0;  // [m] RPE segment, as the odometry literature reports
constexpr int kStages = 6;

struct RunOptions {
  std::string scene = "industrial";
  uint64_t seed = 1;
  std::string out_dir = "out/run";
  std::string dataset;
  double duration_s = 0;
  bool overwrite = false;
  std::string config_file;
  std::vector<std::string> sets;
  bool print_config = false;
};

void Stage(int k, const std::string& text) {
  std::printf("[%d/%d] %s\n", k, kStages, text.c_str());
  std::fflush(stdout);
}

std::string Format(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char text[256];
  std::snprintf(text, sizeof text, format, a, b, c, d);
  return text;
}

double PeakMemoryMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // Linux reports kilobytes
}

// The raw fixes on the dataset clock within the processed span, as antenna positions in ENU.
Trajectory RawGpsInEnu(const DatasetReader& dataset, double end_t) {
  const GpsInput in = ReadingInput([&] { return ReadGpsInput(dataset); });
  if (!in.origin_from_dataset) {
    throw InputError("'" + dataset.Path("meta.yaml") +
                     "' declares no origin: the raw GPS fixes cannot be put in its ENU frame");
  }
  std::vector<GnssFix> kept;
  for (const GnssFix& f : in.fixes) {
    if (f.t <= end_t) kept.push_back(f);
  }
  return FixesInEnu(kept, LocalEnu(in.origin.latitude, in.origin.longitude, in.origin.altitude));
}

void PrintTable(const std::string& title, const std::vector<const MethodEvaluation*>& rows,
                bool se3) {
  std::printf("\n%-44s %8s %8s %8s %8s %8s %9s %6s\n", title.c_str(), "max", "min", "mean", "SD",
              "RMSE", "RPE100m%", "poses");
  for (const MethodEvaluation* m : rows) {
    const EvaluationResult* r = se3 ? (m->se3 ? &*m->se3 : nullptr) : &m->enu;
    const std::string name =
        "  " + m->name + (!se3 && m->enu_alignment == kStartPoseAlignment ? " (start pose)" : "");
    if (!r) continue;
    const ErrorStats& s = r->position_error_m;
    const MethodMetrics mm = MethodMetricsFromEvaluation(m->name, *r, kSegmentM);
    const std::string rpe = mm.rpe ? Format("%9.3f", mm.rpe->translation_pct) : "        -";
    std::printf("%-44s %8.3f %8.3f %8.3f %8.3f %8.3f %s %6d\n", name.c_str(), s.max, s.min, s.mean,
                s.sd, s.rmse, rpe.c_str(), s.count);
  }
}

std::vector<std::pair<std::string, std::string>> ConfigPairs(RunParams params, bool with_sim) {
  std::vector<std::pair<std::string, std::string>> out;
  const ParamSet set = ParamSet::Of(&params);
  for (const auto& [key, entry] : set.entries()) {
    if (with_sim || key.compare(0, 4, "sim.") != 0) out.emplace_back(key, entry.get());
  }
  return out;
}

// Before the config is loaded: a bad --duration is an error even with --print-config.
void CheckDuration(const RunOptions& o) {
  if (o.duration_s != 0 && o.duration_s < kMinDurationS) {
    throw ConfigError("--duration " + Format("%g", o.duration_s) +
                      ": give 0 (whole route) or at least " + Format("%g", kMinDurationS) + " s");
  }
}

void CheckDatasetAndOut(const RunOptions& o, const LoadedRunParams& config) {
  if (!o.dataset.empty() && config.sim_changed) {
    throw ConfigError("sim.* parameters apply when simulating, not to --dataset " + o.dataset);
  }
  if (o.out_dir.empty()) throw ConfigError("--out DIR must not be empty");
}

RunDatasetRequest DatasetRequest(const RunOptions& o, const SimConfig& sim,
                                 const StagedDirectory& run) {
  RunDatasetRequest request;
  request.scene = o.scene;
  request.seed = o.seed;
  request.duration_s = o.duration_s;
  request.sim = sim;
  request.given = o.dataset;
  request.run_dir = o.out_dir;
  request.staged = run.Path("dataset");
  return request;
}

void PrintDatasetStage(const RunDataset& data, const RunOptions& o) {
  if (data.source == RunDataset::Source::kSimulated) {
    const SimulationSummary& s = *data.simulation;
    Stage(1, "dataset: simulated " + data.scene + " seed " + std::to_string(data.seed) +
                 Format(": %.1f s, %.0f m, %.0f revolutions in %.1f s", s.simulated_s,
                        s.route_length_m, s.revolutions, data.wall_s));
  } else {
    Stage(1, std::string("dataset: ") +
                 (data.source == RunDataset::Source::kReused
                      ? "reused the one in " + o.out_dir + "/dataset"
                      : o.dataset) +
                 " (" + data.scene + " seed " + std::to_string(data.seed) +
                 Format(", %.1f s)", data.duration_s));
  }
}

// One estimate of `galio run`, quietly, into RUN/folder: the full system (RUN/ours), or the
// LiDAR-inertial baseline without the GPS and the map (RUN/lidar_inertial). The baseline is a
// run of its own, since the full system feeds the fixes' velocities back into its odometry
// (gps.velocity_aiding).
EstimateSummary EstimateInto(const char* folder, bool with_gps, const RunDataset& data,
                             const LoadedRunParams& config, const RunOptions& o,
                             const StagedDirectory& run) {
  EstimateOptions estimate;
  estimate.dataset = data.dir;
  estimate.sets = config.estimator_sets;
  estimate.quiet = true;
  estimate.duration_s = o.duration_s;
  estimate.out_dir = run.Path(folder);
  estimate.no_gps = !with_gps;
  estimate.write_map = with_gps;
  return RunEstimate(estimate);
}

void PrintOursStage(const EstimateSummary& ours, double data_s) {
  Stage(2, std::string(kOursName) +
               Format(": %.0f revolutions in %.1f s (%.1fx real time)", ours.revolutions,
                      ours.wall_s, data_s / ours.wall_s) +
               Format("; GPS %.0f fixes, %.0f fused, %.0f rejected; %.0f loops closed",
                      ours.gps_fixes, ours.gps_used, ours.gps_rejected, ours.loops_closed) +
               (ours.gps_aligned ? "" : "; never aligned to ENU") +
               (ours.skipped_revolutions > 0
                    ? Format("; %.0f bad revolutions skipped (ours/events.csv)",
                             ours.skipped_revolutions)
                    : "") +
               "; events: " + EventCountsText(EventCounts(ours.events)));
}

void PrintLidarInertialStage(const EstimateSummary& li) {
  Stage(3, std::string(kLidarInertialName) +
               Format(": %.0f revolutions in %.1f s, the estimator without the GPS", li.revolutions,
                      li.wall_s));
}

// The raw fixes over the span the estimators processed.
Trajectory RawGpsOverProcessedSpan(const DatasetReader& dataset, const RunDataset& data,
                                   double duration_s) {
  const double end_t = duration_s > 0 && !dataset.scans().empty()
                           ? dataset.scans().front().t_start + duration_s
                           : data.duration_s;
  Trajectory fixes = RawGpsInEnu(dataset, end_t);
  Stage(4, Format("raw GPS: %.0f fixes", fixes.size()));
  return fixes;
}

RunEvaluation EvaluateAgainstTruth(const DatasetReader& dataset, const StagedDirectory& run,
                                   const EstimateSummary& ours, RunEvaluationInput* input) {
  const auto t_eval = WallClock::now();
  input->truth = ReadingInput([&] { return ReadTum(dataset.Path("ground_truth.tum")); });
  input->gnss_lever_arm_m = dataset.info().gnss_lever_arm_m;
  input->ours = ReadTum(run.Path("ours/trajectory.tum"));
  input->ours_in_enu = ours.gps_aligned;
  input->lidar_inertial = ReadTum(run.Path("lidar_inertial/trajectory.tum"));
  input->segment_m = kSegmentM;
  RunEvaluation ev = EvaluateRun(*input);
  for (const MethodEvaluation* m : {&ev.ours, &ev.lidar_inertial, &ev.gps}) {
    if (!m->problem.empty()) {
      std::fprintf(stderr, "warning: %s not evaluated: %s\n", m->name.c_str(), m->problem.c_str());
    }
  }
  Stage(5, Format("evaluated against the truth in %.1f s", SecondsSince(t_eval)));
  return ev;
}

RunFigures DrawFigures(const std::string& scene, uint64_t seed, const SceneView& scene_view,
                       const Trajectory& truth, const RunEvaluation& ev,
                       const StagedDirectory& run) {
  RunFigureInput in;
  in.scene = scene;
  in.seed = seed;
  in.scene_view = &scene_view;
  in.truth = &truth;
  in.evaluation = &ev;
  in.map_pcd = run.Path("ours/map.pcd");
  in.out_dir = run.Path("");
  RunFigures figures = WriteRunFigures(in);
  for (const std::string& w : figures.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return figures;
}

// How each method was put in ENU for the absolute table.
std::string AlignmentText(bool ours_in_enu) {
  const std::string start_pose =
      "odometry frame moved to the true start pose (position and heading, 4 DoF)";
  return ours_in_enu
             ? std::string("none for ") + kOursName + " (ENU as estimated) and the " + kRawGpsName +
                   " (against the truth's antenna); " + kLidarInertialName + ": " + start_pose
             : std::string("none for the ") + kRawGpsName + " (against the truth's antenna); " +
                   kOursName + " (the GPS never aligned it to ENU) and " + kLidarInertialName +
                   ": " + start_pose;
}

// The absolute table's rows, then the SE(3)-aligned table of the estimates with attitude.
void AddMethodTables(const RunEvaluation& ev, RunReport* report) {
  for (const MethodEvaluation* m : {&ev.ours, &ev.lidar_inertial, &ev.gps}) {
    MethodMetrics row = MethodMetricsFromEvaluation(m->name, m->enu, kSegmentM);
    if (m == &ev.gps) row.rpe.reset();  // fixes have no attitude
    report->methods.push_back(row);
  }
  MethodTable se3{"Position error, SE(3)-aligned",
                  "SE(3) (Umeyama, rotation and translation) over the whole run, per method",
                  {}};
  for (const MethodEvaluation* m : {&ev.ours, &ev.lidar_inertial}) {
    if (m->se3) se3.methods.push_back(MethodMetricsFromEvaluation(m->name, *m->se3, kSegmentM));
  }
  report->more_tables.push_back(se3);
}

RunReport MakeReport(const RunOptions& o, const RunDataset& data, double data_s,
                     const EstimateSummary& ours, const RunEvaluation& ev, int gps_fixes,
                     const RunFigures& figures, const RunParams& params) {
  RunReport report;
  report.dataset =
      data.source == RunDataset::Source::kGiven && data.dir == o.dataset ? o.dataset : "dataset";
  report.scene = data.scene;
  report.seed = data.seed;
  report.duration_s = data_s;
  report.distance_m = ev.ours.enu.path_length_m;
  report.alignment = AlignmentText(ours.gps_aligned);
  report.rpe_segment_m = kSegmentM;
  AddMethodTables(ev, &report);
  report.timing = RunTiming{ours.revolutions, data_s / ours.wall_s, ours.median_ms, ours.p99_ms};
  report.gps_fixes = gps_fixes;
  report.gps_used = ours.gps_used;
  report.gps_rejected = ours.gps_rejected;
  report.loops_closed = ours.loops_closed;
  report.gps_mean_error_en_m = ev.gps_mean_error_en_m;
  report.figures = figures.written;
  report.events = ours.events;
  report.config = ConfigPairs(params, data.source != RunDataset::Source::kGiven);
  report.peak_memory_mb = PeakMemoryMb();
  return report;
}

// The tables and totals on the console, as report.md has them.
void PrintResults(const RunEvaluation& ev, const EstimateSummary& ours, double data_s,
                  size_t gps_fixes, double peak_memory_mb) {
  PrintTable("Position error [m], absolute in ENU", {&ev.ours, &ev.lidar_inertial, &ev.gps}, false);
  PrintTable("Position error [m], SE(3)-aligned", {&ev.ours, &ev.lidar_inertial}, true);
  std::printf(
      "\n%s: %.1fx real time (%.1f s of data in %.1f s), %.1f ms median, %.1f ms p99 per "
      "revolution\n",
      kOursName, data_s / ours.wall_s, data_s, ours.wall_s, ours.median_ms, ours.p99_ms);
  std::printf(
      "GPS: %zu fixes in the data, %d fused, %d rejected; %d loops closed; peak memory "
      "%.0f MB\n",
      gps_fixes, ours.gps_used, ours.gps_rejected, ours.loops_closed, peak_memory_mb);
  if (ev.gps_mean_error_en_m) {
    std::printf(
        "the fixes' mean error over the drive (their common offset, in every absolute "
        "position fused from them): %.2f m east, %.2f m north, %.2f m horizontally\n",
        ev.gps_mean_error_en_m->x(), ev.gps_mean_error_en_m->y(), ev.gps_mean_error_en_m->norm());
  }
}

void Run(const RunOptions& o) {
  const auto start = WallClock::now();
  CheckDuration(o);
  const LoadedRunParams config = LoadRunParams(o.config_file, o.sets);
  if (o.print_config) {
    RunParams copy = config.params;
    std::printf("%s", ParamSet::Of(&copy).Describe().c_str());
    return;
  }
  CheckDatasetAndOut(o, config);
  StagedDirectory run(o.out_dir, o.overwrite);
  const RunDatasetRequest request = DatasetRequest(o, config.params.sim, run);

  // 1. The dataset.
  const RunDataset data = PrepareRunDataset(request);
  ThrowIfStopRequested();
  const double data_s =
      o.duration_s > 0 ? std::min(o.duration_s, data.duration_s) : data.duration_s;
  PrintDatasetStage(data, o);
  const DatasetReader dataset = ReadingInput([&] { return DatasetReader(data.dir); });

  // 2, 3. The full system and, on the second core, the LiDAR-inertial baseline: a run of its
  // own, since the full system feeds the fixes' velocities into its odometry (run_cli_test
  // checks it is `galio estimate --no-gps`). Meanwhile the scene is rendered for the figures
  // and, for a dataset simulated here, the dataset's own pictures.
  const std::string figure_scene = data.source == RunDataset::Source::kGiven ? data.scene : o.scene;
  SceneRender scene(figure_scene, data.seed, data.dir,
                    data.source == RunDataset::Source::kSimulated);
  std::future<EstimateSummary> lidar_inertial = std::async(std::launch::async, [&] {
    return EstimateInto("lidar_inertial", false, data, config, o, run);
  });
  const EstimateSummary ours = EstimateInto("ours", true, data, config, o, run);
  PrintOursStage(ours, data_s);
  PrintLidarInertialStage(lidar_inertial.get());
  const SceneView& scene_view = scene.Get();
  ThrowIfStopRequested();

  // 4. The raw fixes; 5. all three against the truth.
  RunEvaluationInput input;
  input.gps_fixes_enu = RawGpsOverProcessedSpan(dataset, data, o.duration_s);
  const RunEvaluation ev = EvaluateAgainstTruth(dataset, run, ours, &input);
  ThrowIfStopRequested();

  // 6. Figures and report.
  const auto t_report = WallClock::now();
  const RunFigures figures = DrawFigures(figure_scene, data.seed, scene_view, input.truth, ev, run);
  const RunReport report =
      MakeReport(o, data, data_s, ours, ev, static_cast<int>(input.gps_fixes_enu.size()), figures,
                 config.params);
  WriteRunReport(report, run.Path(""));
  WriteRunRecord(run.Path(kRunRecordFile), request);
  Stage(6, Format("figures and report in %.1f s", SecondsSince(t_report)));

  PrintResults(ev, ours, data_s, input.gps_fixes_enu.size(), *report.peak_memory_mb);
  ThrowIfStopRequested();  // the last moment the run can still leave nothing behind
  run.Commit();
  std::printf("wrote %s (report.md, metrics.json", o.out_dir.c_str());
  for (const ReportFigure& f : figures.written) std::printf(", %s", f.file.c_str());
  std::printf(") in %.1f s\n", SecondsSince(start));
}

}  // namespace

void AddRunCommand(CLI::App* app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* cmd = app->add_subcommand(
      "run", "Simulate, estimate with and without GPS, evaluate and report, in one go");
  CLI::Option* scene =
      cmd->add_option("--scene", options->scene, "industrial | harbor | block | scene YAML file")
          ->capture_default_str();
  CLI::Option* seed = cmd->add_option("--seed", options->seed, "random seed of the simulation")
                          ->capture_default_str();
  cmd->add_option("--out", options->out_dir, "output folder DIR")->capture_default_str();
  cmd->add_option("--dataset", options->dataset,
                  "use this dataset instead of simulating one (its scene and seed)")
      ->excludes(scene)
      ->excludes(seed);
  cmd->add_option("--duration", options->duration_s,
                  "seconds to simulate and process; 0: the whole route")
      ->check(FiniteNonNegative())
      ->capture_default_str();
  cmd->add_flag("--overwrite", options->overwrite,
                "replace DIR; its dataset is kept when it was made from the same scene, seed, "
                "duration and sim.* parameters");
  cmd->add_option("--config", options->config_file,
                  "YAML file with sections sim: and estimator: (keys as --print-config lists)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", options->sets,
                  "override a parameter: sim.KEY=VALUE or estimator.KEY=VALUE (repeatable)");
  cmd->add_flag("--print-config", options->print_config,
                "print every parameter with its value, unit and range, then exit");
  cmd->callback([options] {
    const InterruptOnSignal interrupt;
    Run(*options);
  });
}

}  // namespace galio
