#include "apps/estimate_command.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "apps/config_loading.h"
#include "apps/gps_input.h"
#include "apps/input_boundary.h"
#include "apps/input_faults.h"
#include "apps/option_checks.h"
#include "apps/progress_bar.h"
#include "apps/run_pipeline.h"
#include "apps/scan_prefetcher.h"
#include "apps/stop_signal.h"
#include "common/run_event_text.h"
#include "common/stop_request.h"
#include "common/stopwatch.h"
#include "drivers/dataset/dataset_reader.h"
#include "drivers/files/staged_directory.h"
#include "maps/map_store.h"

#ifndef GALIO_VERSION
#define GALIO_VERSION "unknown"
#endif

namespace galio {
namespace {

PipelineOptions PipelineOptionsFor(const EstimateOptions& o, const DatasetInfo& info,
                                   const std::optional<GpsInput>& gps,
                                   std::shared_ptr<const SessionMap> map) {
  PipelineOptions po;
  po.quiet = o.quiet;
  // Absolute, so that a saved map names its sessions' datasets wherever it is read from.
  po.dataset = std::filesystem::absolute(o.dataset).lexically_normal().string();
  po.start_time_utc = info.start_time_utc;
  po.galio_version = GALIO_VERSION;
  po.write_map = o.write_map;
  po.use_gps = gps.has_value();
  if (gps) {
    po.origin = gps->origin;
    po.origin_on_road = gps->origin_from_dataset;
  }
  po.map = std::move(map);
  po.map_dir = o.map_dir;
  po.extend = o.extend;
  return po;
}

// How many revolutions end within the first duration_s of the dataset (0: all of them).
size_t RevolutionsWithin(const DatasetReader& dataset, double duration_s) {
  const std::vector<ScanIndexEntry>& scans = dataset.scans();
  size_t n = scans.size();
  if (duration_s > 0) {
    while (n > 0 && scans[n - 1].t_end > scans.front().t_start + duration_s) --n;
  }
  return n;
}

// One revolution the run could not use, or used with points dropped, reported.
void ReportScanFaults(const LoadedScan& loaded, const ScanIndexEntry& entry, int num_rings,
                      InputFaults* faults) {
  const double duration = entry.t_end - entry.t_start;
  char at[48];
  std::snprintf(at, sizeof(at), "revolution at %.3f s", entry.t_start);
  if (!loaded.skipped.empty()) {
    faults->Add({entry.t_start, duration, "bad_revolution", "skipped", loaded.skipped},
                std::string(at) + " skipped: " + loaded.skipped);
  } else if (loaded.check.dropped() > 0) {
    const std::string what = "lidar/" + entry.file + ": " + loaded.check.Describe(num_rings);
    faults->Add({entry.t_start, duration, "bad_points", "dropped", what},
                std::string(at) + ": dropped " + what);
  }
}

// The first n revolutions through the pipeline, each after the IMU up to (and one sample past)
// its last firing. A revolution that cannot be used is skipped: the IMU runs on to the next
// one, as across a gap in the LiDAR. Returns how many were used. A stop request ends it
// between two revolutions (one revolution's work).
size_t FeedRevolutions(const DatasetReader& dataset, size_t n, const EstimatorConfig& config,
                       RunPipeline* pipeline, ProgressBar* bar, InputFaults* faults) {
  const std::vector<ImuSample>& imu = dataset.imu();
  size_t next_imu = 0, used = 0;
  ScanPrefetcher scans(dataset, config.features, n);
  for (size_t i = 0; i < n; ++i) {
    ThrowIfStopRequested();
    const LoadedScan loaded = scans.Next();
    ReportScanFaults(loaded, dataset.scans()[i], config.features.image.num_rings, faults);
    bar->Update("scans", static_cast<double>(i + 1) / n);
    if (!loaded.skipped.empty()) continue;
    const LidarScan& scan = loaded.scan;
    while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t < scan.t_end)) {
      pipeline->AddImu(imu[next_imu++]);
    }
    pipeline->AddScan(scan, loaded.features, loaded.frontend_ms);
    ++used;
  }
  return used;
}

// The rows dataset_tables.h dropped, reported like the revolutions.
void ReportDroppedRows(const DatasetReader& dataset, InputFaults* faults) {
  for (const RunEvent& e : dataset.dropped_rows()) faults->Add(e, "dropped " + e.detail);
}

// Bytes the GNSS decoder skipped: one event over the log's span (the decoder counts, it does not
// say where), its fixes all kept.
void ReportGnssSkipped(const DatasetReader& dataset, const GpsInput& gps, InputFaults* faults) {
  const std::string skipped = GnssSkippedText(gps.counters);
  if (skipped.empty()) return;
  const double t0 = gps.fixes.front().t, t1 = gps.fixes.back().t;
  const std::string what = dataset.Path("gnss.nmea") + ": skipped " + skipped + "; " +
                           std::to_string(gps.fixes.size()) + " fixes read";
  faults->Add({t0, t1 - t0, "gnss_garbage", "skipped", what}, what);
}

void PrintSummary(const EstimateOptions& o, const PipelineSummary& s, size_t revolutions, bool gps,
                  const InputFaults& faults) {
  std::printf("trajectory: %s/trajectory.tum (%zu poses of %zu revolutions)\n", o.out_dir.c_str(),
              s.final_poses, revolutions);
  if (faults.total() > 0) {
    std::printf("input: %zu revolutions skipped, %zu faults in all (events.csv)\n",
                faults.skipped_revolutions(), faults.total());
  }
  if (s.recoveries > 0) {
    std::printf(
        "odometry: re-anchored on the LiDAR %d times after drifting (status.csv: "
        "recovered)\n",
        s.recoveries);
  }
  if (s.outages_smoothed > 0) {
    std::printf(
        "smoother: %d LiDAR outages re-solved in %.0f ms (trajectory_online.tum: as "
        "estimated at each revolution)\n",
        s.outages_smoothed, s.smoother_ms);
  }
  if (s.map) {
    std::printf("map: %s, tracked %d revolutions (%d registered), %d relocalisations",
                o.map_dir.c_str(), s.map->revolutions, s.map->registered, s.map->relocalizations);
    if (s.map->found_t) std::printf(", first at t = %.1f s", *s.map->found_t);
    std::printf(", lost %d times; %.1f ms per tracked revolution (median), %zu map points\n",
                s.map->lost, s.map->median_ms, s.map->map_points);
    if (s.extended_map) {
      const MapExtensionReport& x = s.extension;
      std::printf(
          "extend: %s now has %zu sessions: %d keyframes added, %d of places it had dropped, "
          "%d inter-session edges; georeference from %d sessions, sigma %.2f %.2f %.2f m\n",
          o.map_dir.c_str(), s.extended_map->sessions.size(), x.keyframes_added, x.duplicates,
          x.inter_session_edges, x.georeference.sessions, x.georeference.sigma_m.x(),
          x.georeference.sigma_m.y(), x.georeference.sigma_m.z());
    }
  } else if (gps) {
    std::printf("gps: %d fixes, %d used, %d rejected%s\n", s.gps_fixes, s.gps_used, s.gps_rejected,
                s.gps_aligned ? "" : " (never aligned)");
    std::printf("loops: %d revisits registered, %d closed, %d rejected (status.csv: loop)\n",
                s.loops.searches, s.loops.accepted, s.loops.rejected);
  }
  std::printf("events: %s (%s/events.csv)\n", EventCountsText(s.event_counts).c_str(),
              o.out_dir.c_str());
}

EstimateSummary Summarize(const PipelineSummary& s) {
  EstimateSummary summary;
  summary.revolutions = s.revolutions;
  summary.median_ms = s.median_ms;
  summary.p99_ms = s.p99_ms;
  summary.gps_fixes = s.gps_fixes;
  summary.gps_used = s.gps_used;
  summary.gps_rejected = s.gps_rejected;
  summary.gps_aligned = s.gps_aligned;
  summary.loops_closed = s.loops.accepted;
  summary.events = s.events;
  return summary;
}

}  // namespace

EstimateSummary RunEstimate(const EstimateOptions& o) {
  const auto wall_start = WallClock::now();
  EstimatorConfig config;
  ParamSet params = ParamSet::Of(&config);
  LoadParams(o.config_file, o.sets, &params);
  if (o.no_imu) config.use_imu = false;
  if (o.print_config) {
    std::printf("%s", params.Describe().c_str());
    return EstimateSummary();
  }
  if (o.dataset.empty()) throw ConfigError("DATASET is required");
  if (o.out_dir.empty()) throw ConfigError("--out RUN is required");
  if (o.extend && o.map_dir.empty()) throw ConfigError("--extend needs --map MAPDIR");
  if (o.extend && !o.write_map) throw ConfigError("--extend and --no-map contradict each other");
  const DatasetReader dataset = ReadingInput([&] { return DatasetReader(o.dataset); });
  std::optional<GpsInput> gps;
  if (!o.no_gps) gps = ReadingInput([&] { return ReadGpsInput(dataset); });
  const std::shared_ptr<const SessionMap> map = ReadMapForRun(o.map_dir);
  StagedDirectory run(o.out_dir, o.overwrite);
  RunPipeline pipeline(config, dataset.info().T_imu_lidar, dataset.info().gnss_lever_arm_m,
                       PipelineOptionsFor(o, dataset.info(), gps, map), run);
  // The fixes are known up front; each joins the graph with the first revolution after it.
  if (gps) {
    for (const GnssFix& f : gps->fixes) pipeline.AddFix(f);
  }
  ProgressBar bar("estimate", !o.quiet);
  InputFaults faults("estimate", &pipeline.events());
  ReportDroppedRows(dataset, &faults);
  if (gps) ReportGnssSkipped(dataset, *gps, &faults);
  const size_t n = RevolutionsWithin(dataset, o.duration_s);
  const size_t used = FeedRevolutions(dataset, n, config, &pipeline, &bar, &faults);
  bar.Finish();
  faults.Finish();
  if (used == 0) {
    // Nothing left to estimate from: the dataset is the problem (exit 2), not the estimator.
    throw ConfigError(dataset.Path("lidar/index.csv") + ": no usable revolution (" +
                      std::to_string(n) + " listed, " +
                      std::to_string(faults.skipped_revolutions()) + " skipped)");
  }
  ThrowIfStopRequested();
  const PipelineSummary s = pipeline.Finish();
  ThrowIfStopRequested();  // the last moment the run can still leave nothing behind
  run.Commit();
  if (s.extended_map) {
    // After the run's own outputs: a run that failed leaves the map as it was, and the
    // generations of maps/map_store.h leave it whole whatever happens while writing.
    WriteSessionMap(o.map_dir, *s.extended_map);
  }
  if (!o.quiet) PrintSummary(o, s, n, gps.has_value(), faults);
  EstimateSummary summary = Summarize(s);
  summary.skipped_revolutions = static_cast<int>(faults.skipped_revolutions());
  summary.wall_s = SecondsSince(wall_start);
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
      ->check(FiniteNonNegative());
  cmd->add_flag("--overwrite", options->overwrite, "replace RUN if it exists");
  cmd->add_flag(
      "--no-map", [options](int64_t) { options->write_map = false; },
      "do not build map.pcd (odometry benchmarks)");
  cmd->add_option("--map", options->map_dir,
                  "localise in this saved map (RUN/map of an earlier run): outputs in its frame");
  cmd->add_flag("--extend", options->extend,
                "with --map: add this session to the map (in place, at the end of the run)");
  cmd->add_flag("--print-config", options->print_config,
                "print every parameter with its value, unit and range, then exit");
  cmd->callback([options] {
    const InterruptOnSignal interrupt;
    RunEstimate(*options);
  });
}

}  // namespace galio
