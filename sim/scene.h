// A simulated world as plain data: terrain, static objects, moving vehicles, water, the route
// the ego vehicle drives, and where on Earth it is. Loaded from a scene YAML file in scenes/
// (see scenes/README.md for the format); random details (tree shapes, scattered objects) come
// from the seed, so one file and one seed give one world.
//
// Frame: local ENU (x east, y north, z up) in metres, origin at the route's start point on the
// ground; `origin` gives that point's WGS84 coordinates.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "sensor_models/ray_query.h"

namespace galio {

struct GeodeticOrigin {
  double latitude = 0;   // [deg]
  double longitude = 0;  // [deg]
  double altitude = 0;   // [m] ellipsoidal height of the ENU origin
};

// Ground height z = Height(x, y): a plane with gentle slopes, smooth undulations and speed
// bumps. Analytic, so MuJoCo's height field and Embree's mesh sample the same surface.
struct Terrain {
  struct Wave {
    double amplitude_m = 0;
    double wavelength_m = 100;
    double direction_deg = 0;  // direction of travel of the wave crest normal, from +x
    double phase_rad = 0;
  };
  struct SpeedBump {
    Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();  // centre line
    double height_m = 0.07;
    double width_m = 2.0;  // along the road, cosine profile
  };
  Eigen::Vector2d grade = Eigen::Vector2d::Zero();  // dz/dx, dz/dy [m/m]
  std::vector<Wave> waves;
  std::vector<SpeedBump> bumps;
  double cell_m = 0.5;  // sampling of the height field and the ground mesh [m]

  double Height(double x, double y) const;
};

// An oriented box standing on its base: buildings, containers, parked trucks, fences, walls.
struct Box {
  std::string kind;  // "building", "container", "truck", "fence", "crane", ...
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // centre of the box [m]
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    // full extents along its own axes [m]
  double yaw_rad = 0;                                // rotation about z
  Material material = Material::kConcrete;
};

// A vertical cylinder: poles, trunks, bollards, crane legs.
struct Cylinder {
  std::string kind;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // centre of the bottom face [m]
  double radius_m = 0.1;
  double height_m = 5;
  Material material = Material::kMetal;
};

// A tree: an opaque trunk and an ellipsoidal canopy that rays partly pass through.
struct Tree {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // trunk foot [m]
  double trunk_radius_m = 0.15;
  double trunk_height_m = 3.0;                              // up to the canopy centre
  Eigen::Vector3d canopy_radii = Eigen::Vector3d(2, 2, 2);  // semi-axes [m]
  double canopy_center_z_m = 4.0;                           // above the base [m]
  double mean_free_path_m = 1.5;  // mean distance a ray travels inside the canopy before a leaf
};

// A vehicle moving along a polyline at constant speed; drives past the ego vehicle.
struct MovingVehicle {
  std::string name;
  std::vector<Eigen::Vector2d> path;  // waypoints on the ground [m]
  bool closed = true;                 // loop the path; otherwise drive back and forth
  double speed_mps = 8.0;
  double start_offset_m = 0;  // arc length at t = 0
  double start_time_s = 0;    // > 0: stands at start_offset_m until then, then drives [s]
  Eigen::Vector3d size = Eigen::Vector3d(10, 2.5, 3.5);  // length, width, height [m]
  Material material = Material::kVehicle;
};

// A polygon of water at a fixed level: LiDAR gets no return, GNSS is unaffected.
struct WaterRegion {
  std::vector<Eigen::Vector2d> polygon;
  double level_m = -1.0;
};

// A stretch of the route driven slower than the cruise speed (a work zone, a gate).
struct SpeedZone {
  double from_m = 0, to_m = 0;  // arc length along the driven path [m]
  double speed_kmh = 10;
};

// The ego route: a polyline the path follower tracks, with a target speed.
struct Route {
  std::vector<Eigen::Vector2d> waypoints;  // first point is the start (ENU origin xy)
  bool closed = true;                      // returns to its start
  double speed_kmh = 20;                   // cruise target
  std::vector<SpeedZone> speed_zones;      // slower stretches (a scenario's speed profile)
  double Length() const;
};

struct Scene {
  std::string name;
  GeodeticOrigin origin;
  Eigen::Vector2d min_xy = Eigen::Vector2d(-100, -100);  // extent of the ground [m]
  Eigen::Vector2d max_xy = Eigen::Vector2d(100, 100);
  Terrain terrain;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Tree> trees;
  std::vector<MovingVehicle> movers;
  std::vector<WaterRegion> water;
  Route route;
};

// Loads a scene by name ("industrial", "harbor", "block": files in the scenes/ folder) or by
// path to a YAML file. Throws ConfigError (common/params.h) naming the file and the
// problem for a missing file, unknown keys, bad values or an inconsistent scene.
Scene LoadScene(const std::string& name_or_path, uint64_t seed);

// Folder that holds the scene files (the source tree's scenes/, or GALIO_SCENES_DIR).
std::string ScenesDirectory();

// Pose of a moving vehicle at time t: centre of its footprint on the ground (z = terrain) and
// heading. Pure function of (mover, t).
struct MoverPose {
  Eigen::Vector2d xy;
  double yaw_rad;
};
MoverPose MoverPoseAt(const MovingVehicle& mover, double t);

// Point and heading at arc length s along the route (clamped to its ends).
MoverPose AlongRoute(const Route& route, double s);

}  // namespace galio
