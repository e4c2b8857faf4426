// A sweep's results: one file per run (written whole, then renamed into place, so a run is
// either recorded or not), gathered into runs.csv (a row per run) and summary.csv (a row per
// point and scene, over its seeds). Formats: sweeps/README.md.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sweep/sweep_runs.h"
#include "sweep/sweep_spec.h"

namespace galio {

struct RunResult {
  std::string id;
  std::string status = "ok";  // ok | failed (a non-zero exit) | crashed (a signal)
  int exit_code = 0;
  double wall_s = 0;                      // [s]
  double peak_mb = 0;                     // the run's peak resident memory [MB]
  std::map<std::string, double> metrics;  // NaN where the run did not give one
  std::string log_tail;                   // the end of its output, for a failed run
};

// The metrics of a finished drive from its drive.json (`diverged`: 1 when the final estimate's
// SE(3)-aligned max error exceeds diverged_m, or it has none). Throws std::runtime_error when
// the file is missing or malformed.
std::map<std::string, double> ReadDriveMetrics(const std::string& drive_json, double diverged_m);

// One run's result file, atomically; and read back (nullopt: none, or unreadable).
void WriteRunResult(const std::string& path, const RunResult& result);
std::optional<RunResult> ReadRunResult(const std::string& path);

// runs.csv: id, every axis, scene, seed, the spec's metrics, status, exit code, wall time,
// peak memory; the runs without a result yet are left out. Atomic.
void WriteRunsCsv(const std::string& path, const SweepSpec& spec, const std::vector<SweepRun>& runs,
                  const std::map<std::string, RunResult>& results);

// summary.csv: per point and scene, each metric's median, mean, p10 and p90 over the runs that
// finished, and how many runs there were, failed and diverged. Atomic.
void WriteSummaryCsv(const std::string& path, const SweepSpec& spec,
                     const std::vector<SweepRun>& runs,
                     const std::map<std::string, RunResult>& results);

// The q-quantile (0..1) of the finite values by linear interpolation (numpy's default); NaN
// when there is none.
double Quantile(std::vector<double> values, double q);

// Writes `text` to path + ".tmp" and renames it into place. Throws std::runtime_error.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace galio
