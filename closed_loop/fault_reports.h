// What the estimator reported of each device fault of a drive: the first of its events of the
// kinds that fault causes (events.csv), from the fault's start to 10 s after its end.
#pragma once

#include <vector>

#include "closed_loop/closed_loop_run.h"
#include "common/run_events.h"

namespace galio {

std::vector<FaultReport> ReportFaults(const std::vector<DeviceFault>& faults,
                                      const std::vector<RunEvent>& events);

}  // namespace galio
