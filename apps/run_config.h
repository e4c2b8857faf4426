// The parameters of `galio run`: the simulator's under `sim.` and the estimator's under
// `estimator.`, loaded from one YAML file (`sim:` and `estimator:` sections) and `--set`, and
// checked together before anything runs.
#pragma once

#include <string>
#include <vector>

#include "estimator/estimator_config.h"
#include "sim/simulation_config.h"

namespace galio {

struct RunParams {
  SimConfig sim;
  EstimatorConfig estimator;

  template <class V>
  void VisitParams(V& v) {
    v.Group("sim", &sim);
    v.Group("estimator", &estimator);
  }
};

struct LoadedRunParams {
  RunParams params;
  // The estimator's part as RunEstimate takes it: key=value without the prefix, the file's
  // values first, then the command line's, in their original text (nothing re-formatted).
  std::vector<std::string> estimator_sets;
  bool sim_changed = false;  // some sim.* parameter was given
};

// Throws ConfigError naming the file or key for anything unknown or malformed.
LoadedRunParams LoadRunParams(const std::string& config_file, const std::vector<std::string>& sets);

}  // namespace galio
