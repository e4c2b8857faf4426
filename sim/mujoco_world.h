// The MuJoCo model of a scene: the terrain as a height field, the static objects and moving
// vehicles as visual-only geoms, lights for rendering, and the ego car of scenes/vehicle.xml.
// Only the car's wheels and the ground collide, so physics costs the same in every scene.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "sim/scene.h"

namespace galio {

struct MujocoWorldOptions {
  double timestep_s = 0.002;      // physics step [s]
  int max_hfield_samples = 1500;  // cap per side of the terrain grid
  int offscreen_width = 1600;     // offscreen framebuffer [px]
  int offscreen_height = 1200;    // [px]
  bool scenery = true;            // false: only ground and car (no boxes, trees, movers, water)
  std::string vehicle_xml;        // path of the car's MJCF; empty: scenes/vehicle.xml
};

// The terrain samples MuJoCo sees: a regular grid over the scene's extent.
struct HfieldGrid {
  Eigen::Vector2d min_xy = Eigen::Vector2d::Zero();
  double step_x = 1, step_y = 1;  // [m] between samples
  int ncol = 2, nrow = 2;         // samples along x and y
  double z_min = 0, z_max = 0;    // range of the sampled heights [m]
};

class MujocoWorld {
 public:
  // Throws std::runtime_error naming the problem when the model does not compile.
  MujocoWorld(const Scene& scene, const MujocoWorldOptions& options);
  ~MujocoWorld();
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;

  mjModel* model() const { return model_; }
  mjData* data() const { return data_; }
  const std::string& xml() const { return xml_; }
  const HfieldGrid& hfield() const { return grid_; }

  // Places the moving vehicles (mocap bodies) where they are at time t [s].
  void PlaceMovers(double t);

  // Puts the car's chassis frame at xy with heading yaw, its wheels' lowest points `clearance_m`
  // above the terrain under them; joints at rest, velocities zero. Calls mj_forward.
  void PlaceCar(const Eigen::Vector2d& xy, double yaw_rad, double clearance_m);

  // Id of a named object; throws std::runtime_error when the model has none.
  int Id(mjtObj type, const std::string& name) const;

 private:
  void FillHfield();

  Terrain terrain_;
  std::vector<MovingVehicle> movers_;
  HfieldGrid grid_;
  std::string xml_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::vector<int> mover_mocap_;  // mocap index of each scene mover
};

// Grid over the scene's extent with spacing close to terrain.cell_m and at most `max_samples`
// per side.
HfieldGrid MakeHfieldGrid(const Scene& scene, int max_samples);

// The name under which the world MJCF includes the car's model (the loader supplies it).
constexpr char kVehicleXmlFile[] = "vehicle.xml";

// The world MJCF as text; it includes kVehicleXmlFile (which the loader finds in its VFS).
std::string WorldXml(const Scene& scene, const HfieldGrid& grid, const MujocoWorldOptions& options);

}  // namespace galio
