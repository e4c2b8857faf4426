// `galio live`: the estimator online, fed by the devices (or their recordings), with the
// outputs of `galio estimate`; a line of state and health once a second; Ctrl-C or SIGTERM
// ends it with everything written.
#pragma once

#include <CLI/CLI.hpp>

namespace galio {

void AddLiveCommand(CLI::App* app);

}  // namespace galio
