// How the estimate reaches the car's controller in a closed-loop drive (closed_loop_run.h).
// Everything is in simulated time, so that a drive never depends on how fast the machine is.
#pragma once

#include <Eigen/Core>

#include "common/params.h"
#include "estimator/estimator_config.h"
#include "sim/simulation_config.h"

namespace galio {

// Which pose the controller steers on.
enum class SteeringPose {
  kOnline,    // galio's output: GPS-aided once the GPS has aligned (trajectory_online.tum)
  kOdometry,  // the LiDAR-inertial odometry alone (trajectory_odometry.tum)
  kTruth,     // the true pose: the reference drive that shows the estimator's share
};

// The LiDAR-IMU extrinsic the estimator is given, wrong by a rotation about one IMU axis and a
// lever-arm offset: the miscalibration a sweep or a scenario studies. The simulator keeps the
// true extrinsic (sim.extrinsics); only what the estimator is told changes.
enum class ErrorAxis { kRoll, kPitch, kYaw };

struct ExtrinsicError {
  double rotation_deg = 0;                            // [deg] about `axis` of the IMU frame
  ErrorAxis axis = ErrorAxis::kYaw;                   // roll x, pitch y, yaw z
  Eigen::Vector3d lever_m = Eigen::Vector3d::Zero();  // added to the translation [m]

  bool any() const { return rotation_deg != 0 || !lever_m.isZero(); }
  Eigen::Vector3d axis_vector() const {
    return axis == ErrorAxis::kRoll    ? Eigen::Vector3d::UnitX()
           : axis == ErrorAxis::kPitch ? Eigen::Vector3d::UnitY()
                                       : Eigen::Vector3d::UnitZ();
  }

  template <class V>
  void VisitParams(V& v) {
    v.Double("rotation_deg", &rotation_deg, "deg", -30, 30,
             "the estimator's LiDAR-IMU rotation is wrong by this");
    v.Enum("axis", &axis,
           {{"roll", ErrorAxis::kRoll}, {"pitch", ErrorAxis::kPitch}, {"yaw", ErrorAxis::kYaw}},
           "the IMU axis of that rotation error");
    v.Vec3("lever_m", &lever_m, "m", "added to the LiDAR translation the estimator is given");
  }
};

struct ClosedLoopConfig {
  SteeringPose pose = SteeringPose::kOnline;
  bool use_gps = true;  // false: the LiDAR-inertial odometry alone (`galio estimate --no-gps`)
  // In a saved map (`--map`), the route is laid onto the path the map's sessions drove and the
  // car steers on its offset from it (taught_route.h); false: on the start found in the map.
  bool teach_and_repeat = true;
  // A revolution's estimate is published this long after its last firing: the time the
  // estimator takes on a vehicle computer (p99 about 25 ms here, docs/benchmarks.md), plus
  // the wait for the fixes and IMU samples it uses (the GNSS velocity within 50 ms after it).
  double processing_s = 0.1;  // [s]
  // The localisation output reaches the controller this long after its time: the bus and the
  // controller's own cycle (a CAN hop plus a 10 ms control period).
  double latency_s = 0.02;  // [s]
  // Safe stop: the car brakes to a stop when the newest estimate is older than this (IMU-only
  // dead reckoning, e.g. through a LiDAR blackout) ...
  double max_estimate_age_s = 3.0;  // [s]
  // ... or when so many revolutions in a row could not be registered (the estimator is lost;
  // 3 s of dead reckoning on the IMU, which the window bridges: a featureless quay).
  // (Not the registration's weakest sigma: it is infinite on every featureless stretch, which
  // the window bridges with the IMU.)
  int max_failed_revolutions = 30;
  // After a safe stop the drive ends once the car has stood still this long.
  double stop_hold_s = 2.0;  // [s]
  // Added to the estimate in the route frame before the controller sees it (tests of the
  // loop: a known offset of the estimate must move the driven path by the same amount).
  Eigen::Vector3d output_offset_m = Eigen::Vector3d::Zero();  // [m] x forward, y left at start
  ExtrinsicError extrinsic_error;  // what the estimator is told of the LiDAR-IMU extrinsic

  template <class V>
  void VisitParams(V& v) {
    v.Enum("pose", &pose,
           {{"online", SteeringPose::kOnline},
            {"odometry", SteeringPose::kOdometry},
            {"truth", SteeringPose::kTruth}},
           "what the controller steers on: galio's output, its odometry alone, or the truth");
    v.Bool("use_gps", &use_gps, "fuse the GPS (false: the LiDAR-inertial odometry alone)");
    v.Bool("teach_and_repeat", &teach_and_repeat,
           "in a saved map, steer on the offset from the path the map's sessions drove");
    v.Double("processing_s", &processing_s, "s", 0.07, 1.0,
             "a revolution's estimate is published this long after its last firing");
    v.Double("latency_s", &latency_s, "s", 0.015, 1.0,
             "the localisation output reaches the controller this much later");
    v.Double("max_estimate_age_s", &max_estimate_age_s, "s", 0.2, 60,
             "safe stop when the newest estimate is older");
    v.Int("max_failed_revolutions", &max_failed_revolutions, "", 1, 1000,
          "safe stop after this many revolutions in a row without registration");
    v.Double("stop_hold_s", &stop_hold_s, "s", 0, 60,
             "after a safe stop, the drive ends once the car has stood this long");
    v.Vec3("output_offset_m", &output_offset_m, "m",
           "test only: offset added to the estimate in the route frame");
    v.Group("extrinsic_error", &extrinsic_error);
  }
};

// Every parameter of a closed-loop drive under one ParamSet: `sim.*`, `estimator.*` and
// `closed_loop.*` (`--set sim.lidar.rpm=900`, `--set closed_loop.latency_s=0.05`).
struct DriveConfig {
  SimConfig sim;
  EstimatorConfig estimator;
  ClosedLoopConfig closed_loop;

  template <class V>
  void VisitParams(V& v) {
    v.Group("sim", &sim);
    v.Group("estimator", &estimator);
    v.Group("closed_loop", &closed_loop);
  }
};

// The limits that follow from causality (the truth spline reaches 2 knots less far than the
// drive, a revolution needs 3 knots after it, the GNSS velocity a revolution uses lies up to
// estimator.gps.velocity_max_offset_s after it) and from the start (the estimator needs its
// initialisation window before the car may leave). Throws ConfigError naming the key.
void CheckDriveConfig(const DriveConfig& config);

}  // namespace galio
