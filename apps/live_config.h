// The parameters of `galio live` beyond the estimator's: where the sensors sit, how their
// clocks are put on one, and the devices' links. Under `live.` beside the estimator's keys,
// so one YAML file serves `galio estimate` and `galio live`.
#pragma once

#include "drivers/velodyne/vlp16_revolution_assembler.h"
#include "estimator/estimator_config.h"
#include "sim/simulation_config.h"

namespace galio {

struct LiveClockConfig {
  double offset_window_s = 2.0;  // receive-time offset windows (receive_offset.h) [s]
  double imu_warmup_s = 0.5;     // IMU samples wait until its offset has seen this long [s]
  // Without a position packet reporting PPS lock within this long of the first data packet,
  // the VLP-16 is taken as free-running and timed by its packets' receive times [s].
  double lidar_lock_wait_s = 1.5;
  // For --imu FILE: a log has no receive times, so its timestamp counter's zero must be given
  // as UTC [unix s]; -1: not given.
  double imu_log_counter_zero_utc_s = -1;

  template <class V>
  void VisitParams(V& v) {
    v.Double("offset_window_s", &offset_window_s, "s", 0.1, 600,
             "window of the receive-time clock offset estimates");
    v.Double("imu_warmup_s", &imu_warmup_s, "s", 0, 60,
             "IMU samples are held until their clock offset has seen this long");
    v.Double("lidar_lock_wait_s", &lidar_lock_wait_s, "s", 0, 60,
             "wait this long for a PPS-locked VLP-16 position packet before timing the LiDAR "
             "by receive time");
    v.Double("imu_log_counter_zero_utc_s", &imu_log_counter_zero_utc_s, "s", -1, 1e10,
             "--imu FILE: UTC (unix seconds) of the LPMS timestamp counter's zero (-1: unset)");
  }
};

struct LiveDevicesConfig {
  int gnss_baud = 9600;        // u-blox NMEA default
  int imu_baud = 115200;       // LPMS-ME1 default
  bool imu_configure = false;  // set rate and format over LP-BUS at start (a real device)
  int imu_rate_hz = 400;       // with imu_configure
  int lidar_position_port = 8308;
  Vlp16AssemblerConfig lidar;

  template <class V>
  void VisitParams(V& v) {
    v.Int("gnss_baud", &gnss_baud, "baud", 1200, 921600, "GNSS receiver serial rate");
    v.Int("imu_baud", &imu_baud, "baud", 1200, 921600, "IMU serial rate");
    v.Bool("imu_configure", &imu_configure,
           "configure the LPMS-ME1 (rate, gyro + accel float32) before streaming");
    v.Int("imu_rate_hz", &imu_rate_hz, "Hz", 5, 400, "with imu_configure: the IMU stream rate");
    v.Int("lidar_position_port", &lidar_position_port, "", 1, 65535,
          "UDP port of the VLP-16 position packets");
    v.Group("lidar", &lidar);
  }
};

struct LiveConfig {
  ExtrinsicsConfig extrinsics;  // the rig: defaults are the simulator's
  LiveClockConfig clock;
  LiveDevicesConfig devices;
  // ENU height of the first IMU pose [m]: the origin is the first fix, not a point on the road.
  double start_height_m = 0;
  int max_backlog = 50;  // revolutions waiting for the estimator; older ones are dropped [-]

  template <class V>
  void VisitParams(V& v) {
    v.Group("extrinsics", &extrinsics);
    v.Group("clock", &clock);
    v.Group("devices", &devices);
    v.Double("start_height_m", &start_height_m, "m", -1e4, 1e4,
             "ENU height of the first IMU pose (the origin is the first GPS fix)");
    v.Int("max_backlog", &max_backlog, "", 1, 100000,
          "revolutions waiting for the estimator beyond this are dropped");
  }
};

// The estimator's keys as `galio estimate` has them, the live ones under `live.`.
struct LiveRunConfig {
  EstimatorConfig estimator;
  LiveConfig live;

  template <class V>
  void VisitParams(V& v) {
    estimator.VisitParams(v);
    v.Group("live", &live);
  }
};

}  // namespace galio
