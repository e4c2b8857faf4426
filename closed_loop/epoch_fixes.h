// One receiver epoch's NMEA block decoded into the fixes `galio estimate` reads from the same
// bytes in gnss.nmea (apps/gps_input.h): those with a position. A fresh decoder per epoch, so
// the fix is there at the epoch's time, not when the next epoch's first sentence arrives (a
// live decoder's only way to know an epoch is complete).
#pragma once

#include <string>
#include <vector>

#include "common/sensor_data.h"

namespace galio {

std::vector<GnssFix> DecodeEpochFixes(const std::string& sentences, double start_time_utc_unix_s);

}  // namespace galio
