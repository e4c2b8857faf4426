// `galio decode velodyne FILE.pcap --out DIR`: a VLP-16 capture (tcpdump / Wireshark /
// VeloView pcap, or a simulated dataset's lidar.pcap) to one binary PCD per revolution,
// DIR/NNNNNN.pcd with fields x y z intensity ring time (LiDAR frame x forward, y left, z up;
// time since the revolution's first firing), and DIR/index.csv `file,t_start,t_end` with times
// in seconds past the top of the hour in which the capture began (the sensor's clock).
// Revolutions are cut at --split-azimuth (default 0 deg: straight ahead, where the packet
// azimuth wraps). Counters of skipped and lost packets go to stderr. DIR appears whole or not at
// all; an unreadable capture or one without VLP-16 data is an input error (exit status 2).
#pragma once

#include <CLI/CLI.hpp>

namespace galio {

// Adds `velodyne` under the `decode` command.
void AddDecodeVelodyneCommand(CLI::App* decode);

}  // namespace galio
