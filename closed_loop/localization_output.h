// galio's estimate as a vehicle's localisation output: a pose at every IMU sample, propagated
// with the IMU from the newest revolution published (as a localisation module runs between
// LiDAR revolutions), with its health, in the route frame R.
//
// The route frame is where the car started: the IMU's levelled pose at the first revolution.
// The estimate reaches it without the truth: the first revolution's pose as the estimator holds
// it now (the anchor A) is R's origin, so every pose handed out is A^-1 T relative to the
// start, levelled. Both move together when the GPS aligns the output to ENU or the graph is
// re-optimised, so those do not jump the car; what they correct in the shape of the drive
// reaches it.
#pragma once

#include <Eigen/Geometry>
#include <deque>
#include <optional>
#include <vector>

#include "common/sensor_data.h"
#include "estimator/estimator.h"
#include "estimator/imu/imu_propagator.h"

namespace galio {

struct LocalizationSample {
  double t = 0;  // [s] the pose's time: an IMU sample's
  Eigen::Isometry3d T_route_imu = Eigen::Isometry3d::Identity();
  double age_s = 0;  // [s] since the revolution it was propagated from
  EstimatorStatus status = EstimatorStatus::kInitializing;  // of that revolution
  bool gps_aligned = false;
  int failed_in_row = 0;  // revolutions in a row without registration, up to that one
};

class LocalizationOutput {
 public:
  explicit LocalizationOutput(const ImuNoiseConfig& imu);

  // Every IMU sample, in time order, as the estimator got it.
  void AddImu(const ImuSample& sample);
  // Revolution e's estimate, usable from t_ready [s] on. T_out: the pipeline's output pose of
  // the revolution (its frame: odometry or ENU); T_anchor: the first revolution's pose in the
  // same frame now.
  void Publish(double t_ready, const ScanEstimate& e, const Eigen::Isometry3d& T_out,
               const Eigen::Isometry3d& T_anchor, bool gps_aligned);
  // The output at the newest IMU sample at or before tau, from the newest revolution ready by
  // then; nullopt before the first is. tau must not decrease between calls.
  std::optional<LocalizationSample> At(double tau);

 private:
  struct Published {
    double t_ready = 0;
    NavState state;                                                  // odometry frame, at e.t
    Eigen::Isometry3d T_route_odom = Eigen::Isometry3d::Identity();  // lev(A)^-1 T_out state^-1
    EstimatorStatus status = EstimatorStatus::kInitializing;
    bool gps_aligned = false;
    int failed_in_row = 0;
  };

  ImuPropagator propagator_;
  std::deque<ImuSample> imu_;
  std::deque<Published> published_;  // the one in use first, then those not ready yet
  int failed_in_row_ = 0;
  bool in_use_ = false;  // published_.front() has been handed out
  NavState propagated_;  // published_.front() propagated to the last sample handed out
};

// The heading of a pose's x axis about the vertical [rad], from +x (east) counter-clockwise.
double YawOf(const Eigen::Isometry3d& T);
// The yaw-and-position part of a pose (its roll and pitch dropped).
Eigen::Isometry3d Levelled(const Eigen::Isometry3d& T);

}  // namespace galio
