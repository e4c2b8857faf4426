// The ego car driving a scene's route in MuJoCo: settle on the suspension, stand still so that
// an estimator can initialise, drive the whole route back to its start, stop.
//
// Time: t = 0 is the start of the static phase; the settling before it has t < 0.
// Pose: T_world_body is the "imu" site of scenes/vehicle.xml (x forward, y left, z up) in the
// scene's ENU frame.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <vector>

#include "common/stamped_pose.h"
#include "sim/mujoco_world.h"
#include "sim/path_follower.h"
#include "sim/scene.h"

namespace galio {

struct VehicleConfig {
  double timestep_s = 0.002;         // physics step [s]
  double settle_s = 2.0;             // settling on the suspension before t = 0 [s]
  double static_start_s = 3.0;       // standing still from t = 0 [s]
  double stop_at_end_s = 2.0;        // standing still after arriving [s]
  double speed_kmh = 0;              // cruise speed; 0: the route's speed_kmh [km/h]
  double start_clearance_m = 0.005;  // wheels above the ground when dropped [m]
  PathFollowerConfig follower;

  template <class V>
  void VisitParams(V& v) {
    v.Double("timestep_s", &timestep_s, "s", 0.0005, 0.005, "MuJoCo physics step");
    v.Double("settle_s", &settle_s, "s", 0.5, 20, "settling time before t = 0");
    v.Double("static_start_s", &static_start_s, "s", 0, 120, "standing still at the start");
    v.Double("stop_at_end_s", &stop_at_end_s, "s", 0, 120, "standing still at the end");
    v.Double("speed_kmh", &speed_kmh, "km/h", 0, 60, "cruise speed (0: the route's)");
    v.Double("start_clearance_m", &start_clearance_m, "m", 0, 0.2,
             "height of the wheels above the ground when the car is dropped");
    v.Group("follower", &follower);
  }
};

class VehicleSim {
 public:
  enum class Phase { kSettle, kStatic, kDrive, kStopped, kFinished };

  // Builds a physics-only world (ground and car; scenery costs time and never touches the
  // wheels) and places the car at the route's start, heading along its first segment.
  VehicleSim(const Scene& scene, const VehicleConfig& config);

  // Advances one physics step; false once the car has stood still stop_at_end_s after arriving.
  // Throws std::runtime_error if MuJoCo diverges. Pose, velocities and time() always describe
  // the same instant (the state after the step).
  bool Step();

  double time() const;  // [s]
  Phase phase() const { return phase_; }
  bool finished() const { return phase_ == Phase::kFinished; }
  Eigen::Isometry3d T_world_body() const;
  Eigen::Vector3d v_world() const;                   // velocity of the body origin [m/s]
  double speed_mps() const;                          // forward speed (odometer) [m/s]
  double distance_m() const { return distance_m_; }  // travelled by the body origin [m]
  double route_length_m() const { return follower_.path().length(); }
  // A generous bound on the time the whole route takes [s]: half the cruise speed on average,
  // plus the standing phases. A drive still going at that time is stuck.
  double time_limit_s() const { return time_limit_s_; }

  void SetPoseSource(PoseSource source) { follower_.SetPoseSource(std::move(source)); }
  const PathFollower& follower() const { return follower_; }
  const DriveCommand& command() const { return command_; }

  // For rendering or inspection. The model has no scenery (see the constructor); its qpos
  // layout is that of any MujocoWorld of the same scene, so a picture of the car in the full
  // scene can copy qpos into a MujocoWorld built with scenery.
  const mjModel* model() const { return world_->model(); }
  const mjData* data() const { return world_->data(); }
  const MujocoWorld& world() const { return *world_; }

 private:
  void Apply(const DriveCommand& command);

  VehicleConfig config_;
  std::unique_ptr<MujocoWorld> world_;
  PathFollower follower_;
  DriveCommand command_;
  Phase phase_ = Phase::kSettle;
  double stopped_since_ = 0;
  double distance_m_ = 0;
  double time_limit_s_ = 0;
  Eigen::Vector2d last_xy_ = Eigen::Vector2d::Zero();
  int imu_site_ = -1, chassis_body_ = -1;
  int steer_left_ = -1, steer_right_ = -1, drive_left_ = -1, drive_right_ = -1;
  std::vector<int> wheel_dofs_;
};

// Drives `scene`'s route and records the body pose every record_dt_s [s] from t = -2 record_dt
// (standing still, so that a spline with knots at those poses is valid from before t = 0) until
// the car has stopped at the end, or until duration_s when duration_s > 0. Poses between physics
// steps are interpolated. `progress` (may be empty) gets the fraction done in [0, 1].
// Throws std::runtime_error when the car gets stuck or leaves the route by more than 5 m.
std::vector<StampedPose> DriveRoute(const Scene& scene, const VehicleConfig& config,
                                    double duration_s, double record_dt_s,
                                    const std::function<void(double fraction)>& progress);
// The same, handing every pose to `on_pose` (may be empty) as soon as it is recorded, for
// consumers that run beside the drive.
std::vector<StampedPose> DriveRoute(const Scene& scene, const VehicleConfig& config,
                                    double duration_s, double record_dt_s,
                                    const std::function<void(double fraction)>& progress,
                                    const std::function<void(const StampedPose&)>& on_pose);

}  // namespace galio
