// How close the car came to the scene's obstacles, measured in the truth on the ground plane:
// the distance from the car body's footprint (vehicle.xml's `body_lower` box, turned with the
// car's yaw) to the footprints of the boxes, cylinders, tree trunks and moving vehicles that
// reach below the car's roof. Zero or less is a collision. (The physics world holds only the
// ground and the car, so MuJoCo has no contacts with the scenery to report; the footprints are
// the same shapes the scenery is built from.)
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sim/scene.h"
#include "sim/vehicle_sim.h"

namespace galio {

class Clearance {
 public:
  // Reads the body footprint from the vehicle's model. `scene` must outlive this.
  Clearance(const Scene& scene, const VehicleSim& vehicle);

  // The clearance at time t for the true body pose; returns it [m] (< 0: overlapping).
  double Add(double t, const Eigen::Isometry3d& T_world_body);

  double min_m() const { return min_m_; }
  bool collided() const { return min_m_ <= 0; }
  const std::string& closest() const { return closest_; }  // the obstacle at the minimum
  double closest_t() const { return closest_t_; }

 private:
  struct Footprint {  // an oriented rectangle, or a circle when half_size is zero
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    double yaw = 0;
    Eigen::Vector2d half = Eigen::Vector2d::Zero();
    double radius = 0;
    std::string name;
  };
  static double Distance(const Footprint& car, const Footprint& obstacle);

  const Scene& scene_;
  std::vector<Footprint> static_;
  Eigen::Vector2d body_center_ = Eigen::Vector2d::Zero();  // footprint centre in the body frame
  Eigen::Vector2d body_half_ = Eigen::Vector2d(2.25, 0.9);
  double min_m_ = 1e9, closest_t_ = 0;
  std::string closest_;
};

}  // namespace galio
