// `galio simulate`: writes a synthetic dataset.
#pragma once

#include <CLI/CLI.hpp>

namespace galio {

// Adds the subcommand to `app`; its callback runs the simulation.
void AddSimulateCommand(CLI::App* app);

}  // namespace galio
