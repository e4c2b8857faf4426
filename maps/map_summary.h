// What `galio map info` prints of a saved map: its sessions, extent, keyframes, pose graph
// and georeference, as plain text.
#pragma once

#include <string>

#include "estimator/mapping/session_map.h"

namespace galio {

std::string MapSummaryText(const SessionMap& map);

}  // namespace galio
