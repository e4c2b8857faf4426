// `galio sweep`: a sensor-noise sweep (sweep/): runs over parameter axes, seeds and scenes,
// resumable, with its tables and report.
#pragma once

#include <CLI/CLI.hpp>

namespace galio {

void AddSweepCommand(CLI::App* app);

}  // namespace galio
