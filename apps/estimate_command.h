// `galio estimate`: runs the estimator on a dataset and writes the run's outputs.
#pragma once

#include <CLI/CLI.hpp>

namespace galio {

void AddEstimateCommand(CLI::App* app);

}  // namespace galio
