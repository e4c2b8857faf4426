// `galio drive`: a closed-loop drive, the car steering on galio's estimate
// (closed_loop/closed_loop_run.h).
#pragma once

#include <CLI/CLI.hpp>

namespace galio {

void AddDriveCommand(CLI::App* app);

}  // namespace galio
