// `galio map locate MAPDIR DATASET`: where in a saved map was a recording? The dataset's
// LiDAR-inertial odometry runs, and every --every revolutions its newest revolution is
// relocalised in the map without a pose guess (with --gps-prior, near the receiver's latest
// fix). One CSV row per attempt (docs/formats.md, "galio map locate"), and a summary line.
#pragma once

#include <CLI/CLI.hpp>

namespace galio {

void AddMapLocateCommand(CLI::App* map_command);

}  // namespace galio
