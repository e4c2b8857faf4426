#include "closed_loop/clearance.h"

#include <algorithm>
#include <cmath>

#include "closed_loop/localization_output.h"

namespace galio {
namespace {

// Obstacles whose underside is higher than this above their base pass over the car [m].
constexpr double kRoofHeight = 2.0;
// Only obstacles within this of the car are measured exactly [m].
constexpr double kNear = 30.0;

Eigen::Vector2d Rotate(double yaw, const Eigen::Vector2d& v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// The corners of a rectangle, counter-clockwise.
std::vector<Eigen::Vector2d> Corners(const Eigen::Vector2d& c, double yaw,
                                     const Eigen::Vector2d& h) {
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector2d& d :
       {Eigen::Vector2d(h.x(), h.y()), Eigen::Vector2d(-h.x(), h.y()),
        Eigen::Vector2d(-h.x(), -h.y()), Eigen::Vector2d(h.x(), -h.y())}) {
    out.push_back(c + Rotate(yaw, d));
  }
  return out;
}

// Signed distance from p to a rectangle (< 0 inside).
double PointToRectangle(const Eigen::Vector2d& p, const Eigen::Vector2d& c, double yaw,
                        const Eigen::Vector2d& h) {
  const Eigen::Vector2d q = Rotate(-yaw, p - c).cwiseAbs() - h;
  const double outside = q.cwiseMax(0.0).norm();
  return outside > 0 ? outside : std::max(q.x(), q.y());
}

}  // namespace

Clearance::Clearance(const Scene& scene, const VehicleSim& vehicle) : scene_(scene) {
  const mjModel* m = vehicle.model();
  const MujocoWorld& world = vehicle.world();
  const int geom = world.Id(mjOBJ_GEOM, "body_lower");
  const int site = world.Id(mjOBJ_SITE, "imu");
  body_half_ = Eigen::Vector2d(m->geom_size[3 * geom], m->geom_size[3 * geom + 1]);
  // Both on the chassis body, neither turned: the footprint's centre in the IMU frame.
  body_center_ = Eigen::Vector2d(m->geom_pos[3 * geom] - m->site_pos[3 * site],
                                 m->geom_pos[3 * geom + 1] - m->site_pos[3 * site + 1]);
  for (const Box& b : scene.boxes) {
    const double underside = b.center.z() - 0.5 * b.size.z();
    if (underside - scene.terrain.Height(b.center.x(), b.center.y()) > kRoofHeight) continue;
    static_.push_back({b.center.head<2>(), b.yaw_rad, 0.5 * b.size.head<2>(), 0, b.kind});
  }
  for (const Cylinder& c : scene.cylinders) {
    static_.push_back({c.base.head<2>(), 0, Eigen::Vector2d::Zero(), c.radius_m, c.kind});
  }
  for (const Tree& t : scene.trees) {
    static_.push_back({t.base.head<2>(), 0, Eigen::Vector2d::Zero(), t.trunk_radius_m, "tree"});
  }
}

double Clearance::Distance(const Footprint& car, const Footprint& o) {
  if (o.half.isZero()) return PointToRectangle(o.center, car.center, car.yaw, car.half) - o.radius;
  // Two rectangles: apart, the distance is the smallest from a corner of one to the other, and
  // a corner inside the other means they overlap.
  const std::vector<Eigen::Vector2d> corners_a = Corners(car.center, car.yaw, car.half);
  const std::vector<Eigen::Vector2d> corners_b = Corners(o.center, o.yaw, o.half);
  double d = 1e9;
  for (const Eigen::Vector2d& p : corners_a) {
    d = std::min(d, PointToRectangle(p, o.center, o.yaw, o.half));
  }
  for (const Eigen::Vector2d& p : corners_b) {
    d = std::min(d, PointToRectangle(p, car.center, car.yaw, car.half));
  }
  if (d <= 0) return d;
  // They can also cross with no corner inside (a plus sign): the separating-axis test finds it.
  for (const double yaw : {car.yaw, car.yaw + M_PI / 2, o.yaw, o.yaw + M_PI / 2}) {
    const Eigen::Vector2d axis(std::cos(yaw), std::sin(yaw));
    double a_lo = 1e18, a_hi = -1e18, b_lo = 1e18, b_hi = -1e18;
    for (const auto& p : corners_a) {
      a_lo = std::min(a_lo, p.dot(axis));
      a_hi = std::max(a_hi, p.dot(axis));
    }
    for (const auto& p : corners_b) {
      b_lo = std::min(b_lo, p.dot(axis));
      b_hi = std::max(b_hi, p.dot(axis));
    }
    if (a_hi < b_lo || b_hi < a_lo) return d;  // separated along this axis
  }
  return 0.0;
}

double Clearance::Add(double t, const Eigen::Isometry3d& T_world_body) {
  Footprint car;
  car.yaw = YawOf(T_world_body);
  car.center = T_world_body.translation().head<2>() + Rotate(car.yaw, body_center_);
  car.half = body_half_;
  const double car_reach = car.half.norm();
  double best = 1e9;
  const std::string* name = nullptr;
  const auto consider = [&](const Footprint& o) {
    const double reach = o.half.isZero() ? o.radius : o.half.norm();
    if ((o.center - car.center).norm() - reach - car_reach > std::min(kNear, best)) return;
    const double d = Distance(car, o);
    if (d < best) {
      best = d;
      name = &o.name;
    }
  };
  for (const Footprint& o : static_) consider(o);
  std::vector<Footprint> movers;
  for (const MovingVehicle& v : scene_.movers) {
    const MoverPose p = MoverPoseAt(v, t);
    movers.push_back({p.xy, p.yaw_rad, 0.5 * v.size.head<2>(), 0, v.name});
  }
  for (const Footprint& o : movers) consider(o);
  if (name && best < min_m_) {
    min_m_ = best;
    closest_ = *name;
    closest_t_ = t;
  }
  return best;
}

}  // namespace galio
