// `galio run`: the main job in one command. Simulates a dataset (or reuses one), runs the full
// system (GPS-aided LiDAR-inertial) and the LiDAR-inertial baseline on it, reads the raw GPS
// fixes, evaluates all three against the truth, prints a table like Table 1 of Zheng et al. and
// writes DIR/report.md, DIR/metrics.json and the figures. DIR appears whole or not at all.
#pragma once

#include <CLI/CLI.hpp>

namespace galio {

void AddRunCommand(CLI::App* app);

}  // namespace galio
