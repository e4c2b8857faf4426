// A whole VLP-16 capture decoded into revolutions: pcap source -> assembler, for
// `galio decode velodyne` and the tests.
#pragma once

#include <string>
#include <vector>

#include "drivers/velodyne/velodyne_sources.h"
#include "drivers/velodyne/vlp16_revolution_assembler.h"

namespace galio {

struct Vlp16Capture {
  std::vector<LidarScan> revolutions;
  Vlp16Counters counters;
  VelodyneSourceCounters source;
  UdpPcapCounters pcap;

  // The counters, one line each, for stderr.
  std::string Summary() const;
};

// Throws std::runtime_error naming the file when it cannot be read as pcap, ConfigError for a
// bad configuration.
Vlp16Capture DecodeVlp16Pcap(const std::string& path, const Vlp16AssemblerConfig& assembler,
                             const VelodyneNetworkConfig& network = {});

}  // namespace galio
