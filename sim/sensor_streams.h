// The IMU's samples and the GNSS receiver's epochs of a drive, computed from its ground-truth
// spline as far as the spline reaches. `galio simulate` makes one call on the whole drive's
// spline; the closed loop calls again after every physics step on a spline that grows, and gets
// the same samples bit for bit: a spline segment depends on its four control poses only, and
// each stream keeps its own next time and its model's random state between calls.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/local_enu.h"
#include "common/sensor_data.h"
#include "estimator/spline/se3_spline.h"
#include "sensor_models/gnss/gps_receiver_model.h"
#include "sensor_models/imu_model.h"
#include "sensor_models/ray_query.h"

namespace galio {

class ImuStream {
 public:
  ImuStream(const ImuConfig& config, uint64_t seed);

  // Appends the samples at the ticks (whole multiples of 1 / rate) before truth.max_time()
  // not emitted yet, and at it too when the spline is `complete` (will not grow); the first is
  // the first tick at or after truth.min_time(). (A tick at the end of a growing spline waits:
  // the spline evaluates its end on the last segment, which would differ in the last bits from
  // the same time evaluated once the spline has grown past it.)
  void EmitUntil(const Se3Spline& truth, bool complete, std::vector<ImuSample>* out);
  // The time of the next sample to come, once the first call has set it.
  const std::optional<double>& next_t() const { return next_t_; }

 private:
  ImuModel model_;
  double rate_hz_;
  std::optional<double> next_t_;
};

// One receiver epoch as a device would send it, and what it was against the truth.
struct GnssEpochRecord {
  double t = 0;                                                // [s] dataset time
  std::string sentences;                                       // the NMEA block of the epoch
  bool valid = false;                                          // the receiver had a fix
  Eigen::Vector3d antenna_fix_enu = Eigen::Vector3d::Zero();   // [m] when valid
  Eigen::Vector3d antenna_true_enu = Eigen::Vector3d::Zero();  // [m]
  int satellites_used = 0;                                     // in the fix
  int satellites_nlos = 0;  // of those, received only by a reflection (the truth's knowledge)
};

class GnssStream {
 public:
  // `origin`: the world frame's ENU origin; `lever_arm_m`: the antenna in the IMU frame.
  GnssStream(const GpsConfig& config, const LocalEnu& origin, double start_unix, uint64_t seed,
             const Eigen::Vector3d& lever_arm_m);

  // Appends the epochs (whole UTC seconds at the configured rate) not emitted yet, up to the
  // spline's end as ImuStream does; the antenna's line of sight traced through `world`.
  void EmitUntil(const Se3Spline& truth, bool complete, const RayQuery& world,
                 std::vector<GnssEpochRecord>* out);
  // What a faulty receiver makes of each epoch before it encodes it; false: it sends nothing.
  using Fault = std::function<bool(GpsEpoch*)>;
  void SetFault(Fault fault) { fault_ = std::move(fault); }

 private:
  Fault fault_;
  GpsReceiverModel model_;
  double start_unix_, period_s_;
  Eigen::Vector3d lever_arm_m_;
  std::optional<double> next_t_;
};

}  // namespace galio
