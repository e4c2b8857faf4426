// `galio stream`: replays a dataset as the rig's devices would send it, at the drive's own
// pace: VLP-16 data and position packets over UDP, the GNSS receiver's and the IMU's bytes over
// pseudo terminals. The other end of `galio live`, for hardware-in-the-loop tests.
#pragma once

#include <CLI/CLI.hpp>

namespace galio {

void AddStreamCommand(CLI::App* app);

}  // namespace galio
