#include "closed_loop/closed_loop_config.h"

#include <cstdio>
#include <string>

#include "sim/pose_recorder.h"

namespace galio {
namespace {

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f s", s);
  return text;
}

}  // namespace

void CheckDriveConfig(const DriveConfig& c) {
  const ClosedLoopConfig& loop = c.closed_loop;
  const double step = c.sim.vehicle.timestep_s;
  // The IMU sample at a time exists once the truth spline reaches it: two knots after it.
  const double imu_reach = 2 * kTruthKnotSpacing + step;
  if (loop.latency_s < imu_reach) {
    throw ConfigError("closed_loop.latency_s = " + Seconds(loop.latency_s) +
                      " is shorter than the IMU can be simulated ahead (" + Seconds(imu_reach) +
                      ": two truth knots and a physics step)");
  }
  // A revolution needs three knots after its end, and its estimate the GNSS velocity up to
  // velocity_max_offset_s after it and the IMU sample past its end.
  const double scan_reach =
      c.estimator.velocity_max_offset_s + 3 * kTruthKnotSpacing + step + 1.0 / c.sim.imu.rate_hz;
  if (loop.processing_s < scan_reach) {
    throw ConfigError("closed_loop.processing_s = " + Seconds(loop.processing_s) +
                      " is shorter than what a revolution's estimate waits for (" +
                      Seconds(scan_reach) +
                      ": estimator.velocity_max_offset_s, three truth knots, a physics step and "
                      "an IMU sample)");
  }
  if (loop.pose == SteeringPose::kTruth) return;
  // The first estimate: the initialisation window of IMU after the first revolution, then one
  // more revolution, published and delivered before the car leaves.
  const double period = 60.0 / c.sim.lidar.rpm;
  const double first_estimate = c.sim.lidar_start_s + c.estimator.init.window_s + 2 * period +
                                loop.processing_s + loop.latency_s;
  if (c.sim.vehicle.static_start_s < first_estimate) {
    throw ConfigError("sim.vehicle.static_start_s = " + Seconds(c.sim.vehicle.static_start_s) +
                      " leaves the estimator no time to initialise before the car drives (it "
                      "needs " +
                      Seconds(first_estimate) + " with this configuration)");
  }
}

}  // namespace galio
