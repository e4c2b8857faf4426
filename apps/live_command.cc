#include "apps/live_command.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/config_loading.h"
#include "apps/input_boundary.h"
#include "apps/live_config.h"
#include "apps/live_feeder.h"
#include "apps/live_inbox.h"
#include "apps/live_loop.h"
#include "apps/live_readers.h"
#include "apps/option_checks.h"
#include "apps/run_pipeline.h"
#include "apps/stop_signal.h"
#include "common/run_event_text.h"
#include "drivers/files/file_output.h"
#include "drivers/files/staged_directory.h"
#include "sensor_models/gnss/utc_time.h"

namespace galio {
namespace {

struct LiveOptions {
  std::string lidar, gnss, imu;
  std::string out_dir;
  std::string config_file;
  std::vector<std::string> sets;
  double duration_s = 0;
  bool no_gps = false;
  bool overwrite = false;
  bool print_config = false;
  std::string map_dir;  // localise in this saved map
};

std::string SourceLine(const LiveInbox& inbox, LiveSource s) {
  const LiveSourceState st = inbox.state(s);
  return std::string(LiveSourceName(s)) + ": " + (st.health.empty() ? "nothing yet" : st.health) +
         (st.ended ? " (ended)" : "");
}

// One line of state and health.
void PrintStatus(double wall_s, const RunPipeline& pipeline, const LiveFeeder& feeder,
                 const LiveInbox& inbox, bool use_gps, bool with_gnss) {
  std::string state = "waiting for data";
  if (const auto& e = pipeline.last_estimate()) {
    char buffer[160];
    if (const auto& T = pipeline.last_pose()) {
      const Eigen::Vector3d p = T->translation();
      std::snprintf(buffer, sizeof buffer, "t %.2f s %s pos %.2f %.2f %.2f m", e->t,
                    EstimatorStatusName(e->status), p.x(), p.y(), p.z());
    } else {  // a run in a saved map, not found in it yet
      std::snprintf(buffer, sizeof buffer, "t %.2f s %s, searching the map", e->t,
                    EstimatorStatusName(e->status));
    }
    state = buffer;
  } else if (feeder.processed() > 0) {
    state = "initialising";
  }
  std::string gps;
  if (use_gps) {
    const GpsPoseGraph& g = pipeline.graph();
    gps = std::string(" | gps ") + (g.aligned() ? "aligned" : "not aligned") + ", " +
          std::to_string(pipeline.gps_fixes()) + " fixes, " + std::to_string(g.accepted()) +
          " used, " + std::to_string(g.rejected()) + " rejected";
  }
  std::printf(
      "live %6.1f s | %s%s | queued %zu scans %zu imu %zu fixes | dropped %llu scans "
      "%llu imu | %s | %s%s%s\n",
      wall_s, state.c_str(), gps.c_str(), feeder.queued_scans(), feeder.queued_imu(),
      feeder.queued_fixes(), static_cast<unsigned long long>(feeder.dropped_scans()),
      static_cast<unsigned long long>(feeder.dropped_imu()),
      SourceLine(inbox, LiveSource::kLidar).c_str(), SourceLine(inbox, LiveSource::kImu).c_str(),
      with_gnss ? " | " : "", with_gnss ? SourceLine(inbox, LiveSource::kGnss).c_str() : "");
  std::fflush(stdout);
}

// live.yaml: the run's clock and what each input did.
void WriteLiveYaml(const std::string& path, const LiveOptions& o, const LiveFeeder& feeder,
                   const LiveInbox& inbox, const std::string& ended) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "time_origin_utc" << YAML::Value << FormatIso8601Utc(*feeder.t0(), 3);
  y << YAML::Key << "time_origin_unix_s" << YAML::Value << *feeder.t0();
  y << YAML::Key << "note" << YAML::Value
    << "t in the run's files is seconds since time_origin_utc (docs/cli.md, galio live: clocks)";
  if (const auto h = inbox.host_to_utc()) {
    y << YAML::Key << "host_to_utc_s" << YAML::Value << *h;
  }
  y << YAML::Key << "ended" << YAML::Value << ended;
  y << YAML::Key << "revolutions" << YAML::Value << YAML::BeginMap << YAML::Key << "processed"
    << YAML::Value << feeder.processed() << YAML::Key << "dropped" << YAML::Value
    << feeder.dropped_scans() << YAML::EndMap;
  y << YAML::Key << "imu_samples_dropped" << YAML::Value << feeder.dropped_imu();
  y << YAML::Key << "inputs" << YAML::Value << YAML::BeginMap;
  const std::pair<LiveSource, std::string> inputs[] = {
      {LiveSource::kLidar, o.lidar}, {LiveSource::kGnss, o.gnss}, {LiveSource::kImu, o.imu}};
  for (const auto& [source, name] : inputs) {
    if (name.empty()) continue;
    const LiveSourceState st = inbox.state(source);
    y << YAML::Key << LiveSourceName(source) << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "input" << YAML::Value << name;
    y << YAML::Key << "health" << YAML::Value << st.health;
    if (st.ended) y << YAML::Key << "ended" << YAML::Value << st.why;
    y << YAML::EndMap;
  }
  y << YAML::EndMap << YAML::EndMap;
  WriteTextOrThrow(path, std::string(y.c_str()) + "\n");
}

// The options the config cannot check: which inputs are given (the config is loaded first, so
// that --print-config needs none).
void CheckInputs(const LiveOptions& o) {
  if (o.lidar.empty()) throw ConfigError("--lidar udp://ADDRESS:PORT or FILE.pcap is required");
  if (o.imu.empty()) throw ConfigError("--imu DEVICE or FILE is required");
  if (o.out_dir.empty()) throw ConfigError("--out RUN is required");
  if (o.no_gps && !o.gnss.empty()) throw ConfigError("--gnss and --no-gps contradict each other");
}

PipelineOptions LivePipelineOptions(const LiveConfig& live, bool use_gps,
                                    std::shared_ptr<const SessionMap> map,
                                    const std::string& map_dir) {
  PipelineOptions po;
  po.name = "live";
  po.use_gps = use_gps;
  po.start_height_m = live.start_height_m;
  po.map = std::move(map);
  po.map_dir = map_dir;
  return po;
}

void PrintSummary(const LiveOptions& o, const PipelineSummary& s, uint64_t revolutions,
                  bool use_gps) {
  std::printf("trajectory: %s/trajectory.tum (%zu poses of %llu revolutions)\n", o.out_dir.c_str(),
              s.final_poses, static_cast<unsigned long long>(revolutions));
  if (use_gps) {
    std::printf("gps: %d fixes, %d used, %d rejected%s\n", s.gps_fixes, s.gps_used, s.gps_rejected,
                s.gps_aligned ? "" : " (never aligned)");
  }
  std::printf("events: %s (%s/events.csv)\n", EventCountsText(s.event_counts).c_str(),
              o.out_dir.c_str());
}

void Run(const LiveOptions& o) {
  LiveRunConfig config;
  ParamSet params = ParamSet::Of(&config);
  LoadParams(o.config_file, o.sets, &params);
  if (o.print_config) {
    std::printf("%s", params.Describe().c_str());
    return;
  }
  CheckInputs(o);
  const bool use_gps = !o.no_gps && !o.gnss.empty();

  // Every input is opened before anything is written: a missing device leaves no RUN. One
  // that cannot be opened is a bad option value (exit status 2).
  LiveLidarReader lidar = ReadingInput([&] { return LiveLidarReader(o.lidar, config.live); });
  LiveImuReader imu = ReadingInput([&] { return LiveImuReader(o.imu, config.live); });
  std::unique_ptr<LiveGnssReader> gnss;
  if (use_gps) {
    gnss = ReadingInput([&] { return std::make_unique<LiveGnssReader>(o.gnss, config.live); });
  }
  const std::shared_ptr<const SessionMap> map = ReadMapForRun(o.map_dir);
  // From here a signal ends the run as Ctrl-C is meant to, never the process: the partial
  // folder is always either committed or removed.
  StopSignal stop;
  StagedDirectory run(o.out_dir, o.overwrite);
  RunPipeline pipeline(config.estimator, config.live.extrinsics.T_imu_lidar(),
                       config.live.extrinsics.gnss_lever_arm_m,
                       LivePipelineOptions(config.live, use_gps, map, o.map_dir), run);
  LiveFeeder feeder(&pipeline, o.duration_s, static_cast<size_t>(config.live.max_backlog));

  LiveInbox inbox;
  ReaderThreads threads(&inbox);
  threads.Start(&lidar);
  threads.Start(&imu);
  if (gnss) threads.Start(gnss.get());
  std::fprintf(stderr, "live: reading lidar %s, imu %s%s%s; Ctrl-C ends the run\n", o.lidar.c_str(),
               o.imu.c_str(), use_gps ? ", gnss " : " (no GPS)", use_gps ? o.gnss.c_str() : "");
  LiveLoop loop(&inbox, &feeder, &threads, &stop, [&](double wall_s) {
    PrintStatus(wall_s, pipeline, feeder, inbox, use_gps, gnss != nullptr);
  });
  const std::string ended = loop.Run();
  threads.Join();
  std::fprintf(stderr, "live: ending (%s) after %llu revolutions\n", ended.c_str(),
               static_cast<unsigned long long>(feeder.processed()));
  if (feeder.processed() == 0) {
    throw std::runtime_error("no revolution was processed (" +
                             SourceLine(inbox, LiveSource::kLidar) + "; " +
                             SourceLine(inbox, LiveSource::kImu) + ")");
  }
  const PipelineSummary s = pipeline.Finish();
  WriteLiveYaml(run.Path("live.yaml"), o, feeder, inbox, ended);
  run.Commit();
  PrintSummary(o, s, feeder.processed(), use_gps);
}

}  // namespace

void AddLiveCommand(CLI::App* app) {
  auto o = std::make_shared<LiveOptions>();
  CLI::App* cmd =
      app->add_subcommand("live", "Run the estimator online on the devices (or their recordings)");
  cmd->add_option("--lidar", o->lidar,
                  "VLP-16: udp://ADDRESS:PORT (local address and data port) or FILE.pcap");
  cmd->add_option("--gnss", o->gnss, "u-blox receiver: serial DEVICE or a log FILE (omit: no GPS)");
  cmd->add_option("--imu", o->imu, "LPMS-ME1: serial DEVICE or an LP-BUS log FILE");
  cmd->add_option("--out", o->out_dir, "output run folder (written when the run ends)");
  cmd->add_option("--config", o->config_file, "YAML file of parameters (estimator and live.*)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", o->sets, "override a parameter: key=value (repeatable)");
  cmd->add_option("--duration", o->duration_s,
                  "stop after SECONDS of LiDAR data from the first revolution (default: until "
                  "Ctrl-C or an input ends)")
      ->check(FiniteNonNegative());
  cmd->add_flag("--no-gps", o->no_gps, "LiDAR-inertial odometry only");
  cmd->add_option("--map", o->map_dir,
                  "localise in this saved map (RUN/map of an earlier run): outputs in its frame");
  cmd->add_flag("--overwrite", o->overwrite, "replace RUN if it exists");
  cmd->add_flag("--print-config", o->print_config,
                "print every parameter with its value, unit and range, then exit");
  cmd->callback([o] { Run(*o); });
}

}  // namespace galio
