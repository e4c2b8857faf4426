// A recorded receiver stream (a dataset's gnss.nmea, a u-blox log of NMEA and / or UBX) read
// whole through GnssStreamDecoder.
#pragma once

#include <string>
#include <vector>

#include "drivers/gnss/gnss_stream_decoder.h"

namespace galio {

struct GnssLog {
  std::vector<GnssFix> fixes;  // every epoch with a UTC time, no-fix ones included (mode 0)
  GnssDecodeCounters counters;
};

// Throws std::runtime_error naming the file when it cannot be read, or when it has bytes but
// not one NMEA sentence or UBX frame (not a receiver log). An empty file gives no fixes.
GnssLog DecodeGnssLog(const std::string& path, double start_time_utc_unix_s = 0.0);

// The fixes with a position (mode 2D or 3D) on the dataset clock: t = UTC - start_time_utc.
// For a simulated dataset these are the simulator's fixes to the resolution of its NMEA.
std::vector<GnssFix> ReadGnssLog(const std::string& path, double start_time_utc_unix_s);

}  // namespace galio
