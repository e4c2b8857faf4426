// The runs of a sweep: its points (the full grid of the axes, or Latin-hypercube samples of
// it) times its scenes and seeds, each with a stable id and the `galio drive` arguments that
// make it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sweep/sweep_spec.h"

namespace galio {

struct SweepRun {
  std::string id;  // "p0003-industrial-s2": the same for the same spec, so a sweep resumes
  int point = 0;
  std::vector<double> values;  // one per axis, in the spec's order (tied ones computed)
  std::string scene;
  uint64_t seed = 1;
};

std::vector<SweepRun> ExpandRuns(const SweepSpec& spec);

// `galio drive`'s arguments for the run (all but --out): in memory, no map, quiet, one thread.
std::vector<std::string> DriveArguments(const SweepSpec& spec, const SweepRun& run);

// A value as the runs' --set and the tables print it.
std::string AxisValueText(double value);

}  // namespace galio
