// A sweep specification (sweeps/*.yaml; format in sweeps/README.md): which parameters vary
// and how, over which scenes and seeds, what each run is, and which metrics to collect. Every
// key and value is checked when the file is read, so a typo or a value out of range is an
// error before anything runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace galio {

// One varied parameter: a `sim.*`, `estimator.*` or `closed_loop.*` key (`galio drive
// --print-config`) and its values, or tied to another axis (value = factor * that axis's).
struct SweepAxis {
  std::string key;
  std::vector<double> values;  // empty when tied
  std::string tied_to;         // the axis it follows
  double factor = 1;
};

enum class SweepRunKind {
  kEstimateGps,    // open loop (the car drives on the truth), GPS-aided estimate
  kEstimateNoGps,  // open loop, LiDAR-inertial odometry alone
  kClosedLoop,     // the car steers on the estimate (a scenario file, or the route)
};

struct SweepSpec {
  std::string file, name, description;
  std::vector<std::string> scenes = {"industrial"};
  std::vector<uint64_t> seeds = {1, 2, 3, 4, 5};
  double duration_s = 60;  // each run's simulated seconds (0: the whole route)
  SweepRunKind run = SweepRunKind::kEstimateGps;
  std::string scenario;  // kClosedLoop: a scenario file (its scene and duration then)
  std::vector<SweepAxis> axes;
  int random_points = 0;  // 0: the full grid; else this many Latin-hypercube points
  uint64_t sampling_seed = 1;
  std::vector<std::string> sets;  // fixed key=value for every run
  std::vector<std::string> metrics;
  double diverged_m = 10;  // a run whose SE(3)-aligned max error exceeds this diverged [m]
};

// The metrics a run can report (drive.json's keys, plus `diverged`).
const std::vector<std::string>& SweepMetricNames();

// Throws ConfigError "<file>: <key path>: <problem>".
SweepSpec LoadSweepSpec(const std::string& file);

}  // namespace galio
