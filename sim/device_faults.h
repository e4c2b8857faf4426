// Timed faults of the devices a real drive has, applied where the devices' data are made, so
// the estimator (and a drive's recording) gets what a faulty device would send:
//   GNSS:  an outage (no sentences: a tunnel), a position jump (a reflected signal locked onto,
//          a spoofer), a slowly growing multipath bias, fixes without satellites (the receiver
//          sends its sentences marked invalid);
//   LiDAR: a blackout (no packets), random packet loss (each UDP data packet, 24 firing
//          sequences, lost with a probability);
//   IMU:   a sample gap (a serial hiccup), a bias step (a shock, a temperature jump).
// (A wrong LiDAR-IMU extrinsic is a fault of the estimator's configuration, not of a device:
// the closed loop applies it where the estimator is set up.) Every fault is a pure function of
// its parameters, the time and the seed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "common/local_enu.h"
#include "common/sensor_data.h"
#include "sensor_models/gnss/gps_receiver_model.h"

namespace galio {

enum class DeviceFaultKind {
  kGpsOutage,
  kGpsJump,
  kGpsRamp,
  kGpsNoFix,
  kLidarBlackout,
  kLidarPacketLoss,
  kImuGap,
  kImuBiasStep,
};

struct DeviceFault {
  DeviceFaultKind kind = DeviceFaultKind::kGpsOutage;
  double t0_s = 0;        // [s] on the drive's clock
  double duration_s = 0;  // [s] the fault holds in [t0, t0 + duration)
  // kGpsJump: the offset [m]; kGpsRamp: its growth [m/s] and cap [m]; both along bearing_deg
  // (clockwise from north).
  double jump_m = 0, ramp_mps = 0, ramp_max_m = 0, bearing_deg = 0;
  double loss_probability = 0;  // kLidarPacketLoss: each packet's chance to be lost
  // kImuBiasStep: added to every reading from t0 on (duration 0: for the rest of the drive).
  Eigen::Vector3d gyro_step_dps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_step_mps2 = Eigen::Vector3d::Zero();

  bool Active(double t) const;
  bool IsGps() const;
  bool IsLidar() const;
  bool IsImu() const;
};

// Its kind's name as scenario files write it: "gps_outage", "gps_jump", ...
std::string DeviceFaultName(DeviceFaultKind kind);
bool DeviceFaultFromName(const std::string& name, DeviceFaultKind* kind);

class DeviceFaults {
 public:
  DeviceFaults() = default;
  DeviceFaults(std::vector<DeviceFault> faults, uint64_t seed);

  // The receiver's epoch as the faulty receiver reports it; false: it sends nothing. The
  // position moves in `origin`'s ENU frame; the Doppler velocity stays (multipath moves the
  // pseudoranges, not the Doppler).
  bool ApplyGnss(const LocalEnu& origin, GpsEpoch* epoch) const;
  // False: the sample never arrives.
  bool ApplyImu(ImuSample* sample) const;
  // False: no packet of the revolution arrives. Otherwise the points of lost packets removed.
  bool ApplyLidar(int64_t revolution, LidarScan* scan) const;

  const std::vector<DeviceFault>& faults() const { return faults_; }

 private:
  std::vector<DeviceFault> faults_;
  uint64_t seed_ = 0;
};

}  // namespace galio
