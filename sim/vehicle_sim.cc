// The drive: phases of the run, actuation of the MuJoCo car, and recording of its pose.
#include "sim/vehicle_sim.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/pose_recorder.h"

namespace galio {
namespace {

MujocoWorldOptions PhysicsOnly(const VehicleConfig& config) {
  MujocoWorldOptions options;
  options.timestep_s = config.timestep_s;
  options.scenery = false;
  options.offscreen_width = 64;  // nobody renders this world into a large picture
  options.offscreen_height = 64;
  return options;
}

// Dimensions read from the model, so vehicle.xml stays the one place that defines the car.
VehicleGeometry GeometryOf(const MujocoWorld& world) {
  const mjModel* m = world.model();
  const mjtNum* front = m->body_pos + 3 * world.Id(mjOBJ_BODY, "fl_corner");
  const mjtNum* rear = m->body_pos + 3 * world.Id(mjOBJ_BODY, "rl_corner");
  const mjtNum* imu = m->site_pos + 3 * world.Id(mjOBJ_SITE, "imu");
  const mjtNum* axle = m->site_pos + 3 * world.Id(mjOBJ_SITE, "rear_axle");
  VehicleGeometry g;
  g.wheelbase_m = front[0] - rear[0];
  g.track_m = 2.0 * front[1];
  g.wheel_radius_m = m->geom_size[3 * world.Id(mjOBJ_GEOM, "rl_tyre")];
  g.mass_kg = mj_getTotalmass(m);
  g.rear_axle_body = Eigen::Vector3d(axle[0] - imu[0], axle[1] - imu[1], axle[2] - imu[2]);
  return g;
}

double CruiseSpeed(const Scene& scene, const VehicleConfig& config) {
  const double kmh = config.speed_kmh > 0 ? config.speed_kmh : scene.route.speed_kmh;
  if (!(kmh > 0)) throw std::runtime_error("route speed must be > 0 km/h");
  return kmh / 3.6;
}

}  // namespace

VehicleSim::VehicleSim(const Scene& scene, const VehicleConfig& config)
    : config_(config),
      world_(std::make_unique<MujocoWorld>(scene, PhysicsOnly(config))),
      follower_(scene.route, CruiseSpeed(scene, config), GeometryOf(*world_), config.follower) {
  const mjModel* m = world_->model();
  imu_site_ = world_->Id(mjOBJ_SITE, "imu");
  chassis_body_ = world_->Id(mjOBJ_BODY, "chassis");
  steer_left_ = world_->Id(mjOBJ_ACTUATOR, "steer_fl");
  steer_right_ = world_->Id(mjOBJ_ACTUATOR, "steer_fr");
  drive_left_ = world_->Id(mjOBJ_ACTUATOR, "drive_rl");
  drive_right_ = world_->Id(mjOBJ_ACTUATOR, "drive_rr");
  for (const char* joint : {"fl_spin", "fr_spin", "rl_spin", "rr_spin"}) {
    wheel_dofs_.push_back(m->jnt_dofadr[world_->Id(mjOBJ_JOINT, joint)]);
  }

  // Start on the first waypoint, heading along the first segment.
  const auto& w = scene.route.waypoints;
  if (w.size() < 2) throw std::runtime_error("route needs at least two waypoints");
  for (const Eigen::Vector2d& p : w) {
    // The ground ends at the scene's extent; a car driving off it would fall.
    const Eigen::Vector2d margin(3.0, 3.0);
    if ((p.array() < (scene.min_xy + margin).array()).any() ||
        (p.array() > (scene.max_xy - margin).array()).any()) {
      throw std::runtime_error("route waypoint (" + std::to_string(p.x()) + ", " +
                               std::to_string(p.y()) + ") is within 3 m of the edge of scene '" +
                               scene.name + "' or outside it");
    }
  }
  const Eigen::Vector2d d = w[1] - w[0];
  world_->PlaceCar(w[0], std::atan2(d.y(), d.x()), config.start_clearance_m);
  world_->data()->time = 0;
  time_limit_s_ = config.static_start_s + config.stop_at_end_s + 60.0 +
                  2.0 * route_length_m() / CruiseSpeed(scene, config);
  last_xy_ = T_world_body().translation().head<2>();
}

double VehicleSim::time() const { return world_->data()->time - config_.settle_s; }

Eigen::Isometry3d VehicleSim::T_world_body() const {
  const mjData* d = world_->data();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * imu_site_);
  T.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * imu_site_);
  return T;
}

Eigen::Vector3d VehicleSim::v_world() const {
  mjtNum v[6];  // angular then linear, world frame
  mj_objectVelocity(world_->model(), world_->data(), mjOBJ_SITE, imu_site_, v, 0);
  return Eigen::Vector3d(v[3], v[4], v[5]);
}

double VehicleSim::speed_mps() const { return v_world().dot(T_world_body().linear().col(0)); }

void VehicleSim::Apply(const DriveCommand& c) {
  mjModel* m = world_->model();
  mjData* d = world_->data();
  d->ctrl[steer_left_] = c.steer_left_rad;
  d->ctrl[steer_right_] = c.steer_right_rad;
  d->ctrl[drive_left_] = c.drive_torque_nm;
  d->ctrl[drive_right_] = c.drive_torque_nm;
  // Brakes act as Coulomb friction in the wheel bearings: a model parameter MuJoCo lets us
  // change between steps.
  for (int dof : wheel_dofs_) m->dof_frictionloss[dof] = c.brake_torque_nm;
}

bool VehicleSim::Step() {
  if (phase_ == Phase::kFinished) return false;
  const double t = time();
  const double speed = speed_mps();
  if (phase_ == Phase::kSettle && t >= 0) phase_ = Phase::kStatic;
  if (phase_ == Phase::kStatic && t >= config_.static_start_s) phase_ = Phase::kDrive;
  if (phase_ == Phase::kDrive && follower_.reached_end() && std::abs(speed) < 0.01) {
    phase_ = Phase::kStopped;
    stopped_since_ = t;
  }
  if (phase_ == Phase::kStopped && t - stopped_since_ >= config_.stop_at_end_s) {
    phase_ = Phase::kFinished;
    return false;
  }
  command_ = follower_.Update(t, T_world_body(), speed, phase_ != Phase::kDrive);
  Apply(command_);
  // mj_step split so that positions and velocities (site poses, cvel) always belong to the
  // current time: mj_step2 integrates to t + dt, mj_step1 evaluates the new state. The brake
  // (frictionloss) enters the constraints in mj_step1, one step after it was set.
  mjData* d = world_->data();
  mj_step2(world_->model(), d);
  mj_step1(world_->model(), d);
  // MuJoCo resets the state after a divergence and only warns: that must not pass unnoticed.
  if (d->warning[mjWARN_BADQACC].number || d->warning[mjWARN_BADQVEL].number ||
      d->warning[mjWARN_BADQPOS].number) {
    throw std::runtime_error("MuJoCo simulation of the car diverged at t = " + std::to_string(t) +
                             " s (try a smaller vehicle.timestep_s)");
  }

  const Eigen::Vector2d xy = T_world_body().translation().head<2>();
  if (phase_ != Phase::kSettle) distance_m_ += (xy - last_xy_).norm();
  last_xy_ = xy;
  return true;
}

std::vector<StampedPose> DriveRoute(const Scene& scene, const VehicleConfig& config,
                                    double duration_s, double record_dt_s,
                                    const std::function<void(double fraction)>& progress) {
  return DriveRoute(scene, config, duration_s, record_dt_s, progress, {});
}

std::vector<StampedPose> DriveRoute(const Scene& scene, const VehicleConfig& config,
                                    double duration_s, double record_dt_s,
                                    const std::function<void(double fraction)>& progress,
                                    const std::function<void(const StampedPose&)>& on_pose) {
  VehicleSim sim(scene, config);
  const double time_limit = duration_s > 0 ? duration_s : sim.time_limit_s();
  std::vector<StampedPose> poses;
  poses.reserve(static_cast<size_t>((time_limit + 2.0 * record_dt_s) / record_dt_s) + 2);

  RouteProximity near_route(scene.route);
  PoseRecorder recorder(record_dt_s, sim.time(), sim.T_world_body());
  const double t_stop = duration_s > 0 ? duration_s : 1e300;
  double reported = -1;
  while (sim.Step()) {
    const double t = sim.time();
    const Eigen::Isometry3d T = sim.T_world_body();
    recorder.Step(t, T, t_stop, [&](const StampedPose& p) {
      poses.push_back(p);
      if (on_pose) on_pose(p);
    });

    if (duration_s > 0 && t >= duration_s) break;
    if (t > time_limit) {
      throw std::runtime_error("vehicle did not finish the route of scene '" + scene.name +
                               "' within " + std::to_string(time_limit) + " s");
    }
    if (sim.phase() == VehicleSim::Phase::kDrive &&
        !near_route.Within(T.translation().head<2>(), 5.0)) {
      throw std::runtime_error("vehicle left the route of scene '" + scene.name +
                               "' at t = " + std::to_string(t) + " s");
    }
    if (progress) {
      const double fraction =
          duration_s > 0 ? t / duration_s
                         : sim.follower().progress_m() / std::max(sim.route_length_m(), 1e-9);
      if (fraction >= reported + 0.01) {
        reported = fraction;
        progress(std::clamp(fraction, 0.0, 1.0));
      }
    }
  }
  if (progress) progress(1.0);
  return poses;
}

}  // namespace galio
