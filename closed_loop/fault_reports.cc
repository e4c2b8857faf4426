#include "closed_loop/fault_reports.h"

#include <algorithm>
#include <string>

namespace galio {
namespace {

// The event kinds a device fault shows as when the estimator notices it; none for the faults
// it is meant to ride through without a word (lost packets, a bias step).
std::vector<std::string> ExpectedEvents(DeviceFaultKind kind) {
  switch (kind) {
    case DeviceFaultKind::kGpsOutage:
    case DeviceFaultKind::kGpsNoFix:
      return {"gps_outage"};
    case DeviceFaultKind::kGpsJump:
    case DeviceFaultKind::kGpsRamp:
      return {"gps_wrong", "gps_rejected"};
    case DeviceFaultKind::kLidarBlackout:
      return {"lidar_gap"};
    case DeviceFaultKind::kImuGap:
      return {"imu_gap"};
    default:
      return {};
  }
}

}  // namespace

std::vector<FaultReport> ReportFaults(const std::vector<DeviceFault>& faults,
                                      const std::vector<RunEvent>& events) {
  std::vector<FaultReport> out;
  for (const DeviceFault& f : faults) {
    FaultReport r;
    r.fault = f;
    const std::vector<std::string> kinds = ExpectedEvents(f.kind);
    r.expects_event = !kinds.empty();
    for (const RunEvent& e : events) {
      if (std::find(kinds.begin(), kinds.end(), e.kind) == kinds.end()) continue;
      // Overlapping the fault, or reported up to 10 s after it.
      if (e.t_s + e.duration_s < f.t0_s || e.t_s > f.t0_s + f.duration_s + 10.0) continue;
      r.detected = true;
      r.reported_t = e.t_s;
      r.kind = e.kind;
      r.action = e.action;
      r.detail = e.detail;
      break;
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace galio
