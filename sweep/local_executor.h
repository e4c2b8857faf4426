// A sweep's runs on this machine: up to `jobs` `galio drive` processes at once, each into its
// own folder, its output to a log there. A run that fails or crashes is recorded with its exit
// status and the tail of its log; it never stops the sweep. Each finished run's result file is
// written before the next starts. A stop request (Ctrl-C) ends the running children and
// returns; the results written stay.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sweep/sweep_results.h"
#include "sweep/sweep_runs.h"
#include "sweep/sweep_spec.h"

namespace galio {

struct ExecutorOptions {
  int jobs = 1;
  std::string galio;    // the binary to run
  std::string out_dir;  // the sweep folder: runs go to OUT/runs/ID/
  bool keep = false;    // keep each run's folder (its drive's files), not just its result
};

// The folder and result file of a run.
std::string RunFolder(const ExecutorOptions& o, const SweepRun& run);
std::string RunResultPath(const ExecutorOptions& o, const SweepRun& run);

// One run, finished: its result (also written to RunResultPath).
using RunFinished = std::function<void(const RunResult&)>;

void RunLocally(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                const ExecutorOptions& options, const RunFinished& finished);

// What a finished child left: its result, from its exit status, its drive.json and its log.
RunResult CollectRun(const SweepSpec& spec, const SweepRun& run, const ExecutorOptions& options,
                     int wait_status, double wall_s, double peak_mb);

}  // namespace galio
