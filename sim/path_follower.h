// The driver of the ego car: pure-pursuit steering on a smoothed copy of the route (with the
// path's curvature fed forward, so that the car does not cut corners) and a speed
// controller that respects comfortable limits (accelerate <= 1.5 m/s^2, brake <= 3 m/s^2,
// corner at <= 2 m/s^2 lateral). The controller only sees a pose source (the true pose by
// default, an estimator's output in closed-loop runs) and the odometer speed.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <vector>

#include "sim/scene.h"

namespace galio {

struct PathFollowerConfig {
  double control_period_s = 0.01;       // controller update interval [s]
  double lookahead_min_m = 1.5;         // pure-pursuit lookahead at standstill [m]
  double lookahead_time_s = 0.5;        // lookahead grows by speed * this [s]
  double corner_radius_m = 15.0;        // preferred radius of the arcs that round corners [m]
  double min_turn_radius_m = 4.8;       // tightest arc (steering limit, rear axle) [m]
  double max_corner_cut_m = 0.6;        // preferred largest distance of an arc from the route [m]
  double corner_smoothing_m = 3.0;      // moving-average length that eases curvature in and out [m]
  double max_steer_deg = 35.0;          // wheel angle limit [deg]
  double steer_rate_dps = 90.0;         // wheel angle rate limit [deg/s]
  double curvature_preview_s = 0.15;    // feed-forward curvature is taken this far ahead [s]
  double accel_max_mps2 = 1.5;          // longitudinal acceleration limit [m/s^2]
  double decel_max_mps2 = 3.0;          // braking limit [m/s^2]
  double decel_plan_mps2 = 1.5;         // braking used when planning the speed profile [m/s^2]
  double lateral_accel_max_mps2 = 2.0;  // cornering limit [m/s^2]
  double speed_kp = 1.0;                // speed loop gain [(m/s^2)/(m/s)]
  double speed_ki = 0.3;                // speed loop integral gain [(m/s^2)/m]
  double end_speed_mps = 0.3;           // creeping speed for the last metres [m/s]

  template <class V>
  void VisitParams(V& v) {
    v.Double("control_period_s", &control_period_s, "s", 0.001, 0.1, "controller update interval");
    v.Double("lookahead_min_m", &lookahead_min_m, "m", 0.5, 20, "pure-pursuit lookahead at rest");
    v.Double("lookahead_time_s", &lookahead_time_s, "s", 0, 5, "lookahead growth with speed");
    v.Double("corner_radius_m", &corner_radius_m, "m", 1, 200, "preferred corner arc radius");
    v.Double("min_turn_radius_m", &min_turn_radius_m, "m", 1, 50, "tightest corner arc radius");
    v.Double("max_corner_cut_m", &max_corner_cut_m, "m", 0.05, 10,
             "preferred largest distance of a corner arc from the route polyline");
    v.Double("corner_smoothing_m", &corner_smoothing_m, "m", 0, 20,
             "length of the two moving averages that turn arcs into clothoid-like curves");
    v.Double("max_steer_deg", &max_steer_deg, "deg", 5, 35, "wheel angle limit");
    v.Double("steer_rate_dps", &steer_rate_dps, "deg/s", 5, 1000, "wheel angle rate limit");
    v.Double("curvature_preview_s", &curvature_preview_s, "s", 0, 2,
             "preview of the feed-forward path curvature (covers the steering lag)");
    v.Double("accel_max_mps2", &accel_max_mps2, "m/s^2", 0.1, 5, "acceleration limit");
    v.Double("decel_max_mps2", &decel_max_mps2, "m/s^2", 0.1, 8, "braking limit");
    v.Double("decel_plan_mps2", &decel_plan_mps2, "m/s^2", 0.1, 8,
             "braking assumed by the speed profile");
    v.Double("lateral_accel_max_mps2", &lateral_accel_max_mps2, "m/s^2", 0.1, 8,
             "lateral acceleration limit in curves");
    v.Double("speed_kp", &speed_kp, "1/s", 0, 20, "speed loop proportional gain");
    v.Double("speed_ki", &speed_ki, "1/s^2", 0, 20, "speed loop integral gain");
    v.Double("end_speed_mps", &end_speed_mps, "m/s", 0.05, 2, "speed of the final approach");
  }
};

// The route with its corners replaced by circular arcs, then smoothed so that curvature (and
// with it the steering angle) changes gradually, as a driver steers; sampled every 25 cm, with
// the speed profile the car can follow on it.
class ReferencePath {
 public:
  struct Sample {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    double heading = 0;    // [rad] from +x
    double curvature = 0;  // [1/m], > 0 turning left
  };
  ReferencePath(const Route& route, double cruise_mps, const PathFollowerConfig& config);

  double length() const { return step_ * static_cast<double>(samples_.size() - 1); }
  // Interpolated sample at arc length s; beyond the ends the path continues straight.
  Sample At(double s) const;
  // Arc length of the point of the path nearest to p within [s_lo, s_hi].
  double Project(const Eigen::Vector2d& p, double s_lo, double s_hi) const;
  // Speed the car should have at s [m/s] (0 at the end of the path).
  double Speed(double s) const;

 private:
  double step_ = 0.25;
  std::vector<Sample> samples_;
  std::vector<double> speed_;
};

// Distance [m] from p to the route polyline (closing segment included for closed routes).
double DistanceToRoute(const Route& route, const Eigen::Vector2d& p);

// DistanceToRoute(route, p) <= distance_m for a point that moves along the route in small steps
// (the car at every physics step), in O(1) per call instead of O(route): it looks at a few
// segments around the nearest one of the previous call, which bound the distance from above,
// and searches the whole route only when they are all farther than distance_m. The answer is
// always exactly that of DistanceToRoute.
class RouteProximity {
 public:
  explicit RouteProximity(const Route& route) : route_(route) {}
  bool Within(const Eigen::Vector2d& p, double distance_m);

 private:
  const Route& route_;
  size_t last_ = 0;  // nearest segment at the previous call
};

// What the car's geometry tells the controller.
struct VehicleGeometry {
  double wheelbase_m = 2.7;
  double track_m = 1.55;
  double wheel_radius_m = 0.33;
  double mass_kg = 1500;
  Eigen::Vector3d rear_axle_body = Eigen::Vector3d(-1.35, 0, -1.02);  // in the body frame [m]
};

struct DriveCommand {
  double steer_left_rad = 0, steer_right_rad = 0;  // front wheel angles, > 0 to the left
  double drive_torque_nm = 0;                      // at each rear wheel
  double brake_torque_nm = 0;                      // at each wheel
};

// The pose the controller steers on at time t; nullopt when there is none it may drive on
// (no localisation yet, or it is lost): the car then brakes to a stop.
using PoseSource = std::function<std::optional<Eigen::Isometry3d>(double t)>;

class PathFollower {
 public:
  PathFollower(const Route& route, double cruise_mps, const VehicleGeometry& geometry,
               const PathFollowerConfig& config);

  // Steer on poses from `source` instead of the true pose; an empty function restores truth.
  void SetPoseSource(PoseSource source) { pose_source_ = std::move(source); }

  // Command for time t [s]. `hold` keeps the car braked at rest. The pose source is asked only
  // every control_period_s; in between the last command is returned.
  DriveCommand Update(double t, const Eigen::Isometry3d& T_world_body_true, double speed_mps,
                      bool hold);

  const ReferencePath& path() const { return path_; }
  const VehicleGeometry& geometry() const { return geometry_; }
  double progress_m() const { return s_; }  // arc length of the body on the path
  double reference_speed() const { return v_ref_; }
  bool reached_end() const { return reached_end_; }

 private:
  double Steer(const Eigen::Isometry3d& T_world_body, double speed_mps) const;

  PathFollowerConfig config_;
  VehicleGeometry geometry_;
  ReferencePath path_;
  PoseSource pose_source_;
  DriveCommand command_;
  double next_update_t_ = -1e300;
  double last_t_ = 0;
  double s_ = 0;
  double v_ref_ = 0;
  double integral_ = 0;
  double steer_ = 0;  // bicycle-model wheel angle [rad]
  bool reached_end_ = false;
};

}  // namespace galio
