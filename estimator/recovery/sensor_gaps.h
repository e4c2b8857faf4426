// Sensor gaps as the estimator meets them: the IMU's (between samples) and the LiDAR's
// (between revolutions), each a RunEvent (common/run_events.h) saying how long it lasted and
// what the estimator did about it. A short IMU gap is bridged in the preintegration
// (ImuNoiseConfig::gap_s); a long one is a LiDAR-only stretch, reported once the IMU is fused
// again (the window restarted) or the run ends. Inside a moving start's bootstrap neither
// applies: the bootstrap is LiDAR-only anyway, and a gap in its gravity window restarts the
// window (moving_start.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/run_events.h"

namespace galio {

struct SensorGapConfig {
  // IMU gaps up to this long are bridged; longer ones are a LiDAR-only stretch (the pose from
  // registration, constant-velocity prediction) and the window restarts after them [s]; 0:
  // none is bridged. Over half a second, interpolated readings under the gap noise still
  // predict to a few cm (a position sigma of 18 cm).
  double imu_bridge_max_s = 0.5;
  // Inside a moving start's gravity window IMU gaps up to this are bridged the same way, and
  // longer ones restart the window after them (moving_start.h: there the interpolation's
  // error goes into the frame's tilt unweighted, about d^3 / 12 times the change of roll rate
  // or acceleration, so 0.1 s costs under 0.01 deg and 0.45 s a tenth of a degree) [s].
  double bootstrap_bridge_max_s = 0.1;
  double lidar_gap_s = 0.25;  // revolutions missing for longer are a lidar_gap event [s]
  double gps_outage_s = 3.0;  // no fix for longer (GPS on) is a gps_outage event [s] (pipeline)

  template <class V>
  void VisitParams(V& v) {
    v.Double("imu_bridge_max_s", &imu_bridge_max_s, "s", 0, 1e6,
             "IMU gaps up to this are bridged; longer ones are a LiDAR-only stretch");
    v.Double("bootstrap_bridge_max_s", &bootstrap_bridge_max_s, "s", 0, 1e6,
             "IMU gaps up to this in a moving start's gravity window are bridged; longer ones "
             "restart the window after them");
    v.Double("lidar_gap_s", &lidar_gap_s, "s", 0, 1e6,
             "revolutions missing for longer are reported as a lidar_gap event");
    v.Double("gps_outage_s", &gps_outage_s, "s", 0, 1e6,
             "no GPS fix for longer is reported as a gps_outage event");
  }
};

class SensorGapMonitor {
 public:
  // imu_gap_s: ImuNoiseConfig::gap_s; use_imu: the estimator fuses the IMU at all.
  SensorGapMonitor(const SensorGapConfig& config, double imu_gap_s, bool use_imu);

  const SensorGapConfig& config() const { return config_; }
  // Consecutive IMU samples at t_prev < t.
  void Imu(double t_prev, double t);
  // A revolution over [t_start, t_end]; `action`: how the estimator crosses a gap before it.
  void Revolution(double t_start, double t_end, const char* action);
  // A revolution went LiDAR-only because the IMU did not cover it.
  void LidarOnly() { ++lidar_only_revolutions_; }
  // The IMU is fused again at revolution time t (the window restarted when `restarted`).
  void ImuFused(double t, bool restarted);
  // A moving start's LiDAR-only bootstrap revolution ending at t met an IMU gap after t_prev;
  // `restarted`: its gravity window restarted after it (moving_start.h). The gap's event says
  // so (action bootstrap_restarted, else lidar_only) once the gap is over.
  void InBootstrap(double t_prev, double t, bool restarted);
  // The bootstrap ended at revolution time t: a gap it met that lasts beyond t is the fused
  // estimator's again (bridged, or a LiDAR-only stretch reported when the IMU is back).
  void BootstrapEnded(double t);
  // The events found so far, handed over once; `final`: the run ended, a long IMU gap still
  // open is reported as it stands (also one the IMU never came back from).
  std::vector<RunEvent> Take(bool final);

 private:
  // The bootstrap's gaps over by time t, into ready_ with what was done.
  void ReleaseBootstrapGaps(double t);

  SensorGapConfig config_;
  double imu_gap_s_;
  bool use_imu_;
  std::vector<RunEvent> ready_;
  std::optional<RunEvent> long_gap_;  // reported when the IMU is fused again
  struct BootstrapGap {
    RunEvent event;
    bool restarted = false;  // the bootstrap's gravity window restarted after it
  };
  std::vector<BootstrapGap> bootstrap_gaps_;  // met by the bootstrap, reported once over
  int lidar_only_revolutions_ = 0;
  std::optional<double> last_scan_end_;
  std::optional<double> last_imu_t_;  // the newest sample's time
};

}  // namespace galio
