// `galio estimate`: runs the estimator on a dataset and writes the run's outputs.
// RunEstimate() is the same job as a function, for `galio run`.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "common/run_events.h"

namespace galio {

struct EstimateOptions {
  std::string dataset;
  std::string out_dir;
  std::string config_file;
  std::vector<std::string> sets;  // key=value overrides
  bool no_gps = false;
  bool no_imu = false;
  bool overwrite = false;
  bool print_config = false;
  bool quiet = false;     // no progress bar, no summary line
  bool write_map = true;  // map.pcd (the baselines of `galio run` skip it)
  double duration_s = 0;  // [s] 0: the whole dataset
  std::string map_dir;    // localise in this saved map (RUN/map of an earlier run)
  bool extend = false;    // and add the session to it (written in place at the end)
};

struct EstimateSummary {
  int revolutions = 0;
  double wall_s = 0;                 // [s] the whole run, reading included
  double median_ms = 0, p99_ms = 0;  // per revolution
  int gps_fixes = 0, gps_used = 0, gps_rejected = 0;
  bool gps_aligned = false;
  int loops_closed = 0;          // loop closures the GPS pose graph took
  int skipped_revolutions = 0;   // unreadable or failing the point check (events.csv)
  std::vector<RunEvent> events;  // what the run survived (RUN/events.csv), in time order
};

// Throws ConfigError for bad options, config or dataset (a bad revolution is skipped; no
// usable revolution at all is a ConfigError), std::runtime_error for a failure while running.
EstimateSummary RunEstimate(const EstimateOptions& options);

void AddEstimateCommand(CLI::App* app);

}  // namespace galio
