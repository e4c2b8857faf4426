// Every parameter of a simulation run, grouped by module. YAML files and `--set key=value`
// address them by dotted keys (`lidar.rpm`, `gps.elevation_mask_deg`, ...); `galio simulate
// --print-config` lists them with units, ranges and defaults.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "sensor_models/gnss/gps_receiver_model.h"
#include "sensor_models/imu_model.h"
#include "sensor_models/vlp16_model.h"
#include "sim/session.h"
#include "sim/vehicle_sim.h"

namespace galio {

// Where the sensors sit on the body (IMU) frame: x forward, y left, z up.
struct ExtrinsicsConfig {
  Eigen::Vector3d lidar_translation_m = Eigen::Vector3d(0.10, 0.0, 0.55);  // IMU -> LiDAR [m]
  Eigen::Vector3d lidar_rpy_deg = Eigen::Vector3d(0.0, 0.0, 0.0);          // roll, pitch, yaw [deg]
  Eigen::Vector3d gnss_lever_arm_m = Eigen::Vector3d(0.0, 0.0, 0.12);  // antenna in IMU frame [m]

  Eigen::Isometry3d T_imu_lidar() const;

  template <class V>
  void VisitParams(V& v) {
    v.Vec3("lidar_translation_m", &lidar_translation_m, "m", "LiDAR origin in the IMU frame");
    v.Vec3("lidar_rpy_deg", &lidar_rpy_deg, "deg",
           "LiDAR orientation in the IMU frame, roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll))");
    v.Vec3("gnss_lever_arm_m", &gnss_lever_arm_m, "m",
           "GNSS antenna phase centre in the IMU frame");
  }
};

// A NovAtel-class GNSS/INS reference: the truth plus centimetre-level correlated error.
struct ReferenceInsConfig {
  double rate_hz = 100.0;            // output rate [Hz]
  double position_sigma_m = 0.02;    // per axis [m]
  double attitude_sigma_deg = 0.03;  // per axis [deg]
  double correlation_time_s = 10.0;  // Gauss-Markov time constant [s]

  template <class V>
  void VisitParams(V& v) {
    v.Double("rate_hz", &rate_hz, "Hz", 1, 400, "reference solution rate");
    v.Double("position_sigma_m", &position_sigma_m, "m", 0, 1, "reference position error sigma");
    v.Double("attitude_sigma_deg", &attitude_sigma_deg, "deg", 0, 1,
             "reference attitude error sigma");
    v.Double("correlation_time_s", &correlation_time_s, "s", 0.1, 1000,
             "time constant of the reference error");
  }
};

struct SimConfig {
  std::string start_time_utc = "2026-06-01T02:00:00Z";  // UTC of dataset t = 0 (ISO 8601)
  double ground_truth_rate_hz = 200.0;                  // ground_truth.tum rate [Hz]
  double lidar_start_s = 0.1;                           // first revolution starts here [s]
  VehicleConfig vehicle;
  Vlp16Config lidar;
  ImuConfig imu;
  GpsConfig gps;
  ExtrinsicsConfig extrinsics;
  ReferenceInsConfig reference;
  SessionConfig session;

  template <class V>
  void VisitParams(V& v) {
    v.String("start_time_utc", &start_time_utc, {}, "UTC time of t = 0, ISO 8601 (…Z)");
    v.Double("ground_truth_rate_hz", &ground_truth_rate_hz, "Hz", 10, 1000,
             "rate of ground_truth.tum");
    v.Double("lidar_start_s", &lidar_start_s, "s", 0.05, 10, "start of the first revolution");
    v.Group("vehicle", &vehicle);
    v.Group("lidar", &lidar);
    v.Group("imu", &imu);
    v.Group("gps", &gps);
    v.Group("extrinsics", &extrinsics);
    v.Group("reference", &reference);
    v.Group("session", &session);
  }
};

}  // namespace galio
