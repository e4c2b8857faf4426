// Loads a scene file (format: scenes/README.md). Explicit objects come first, in file order,
// then the objects of the seeded `rows:` generators; then the whole scene is checked.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <random>
#include <sstream>

#include "common/params.h"
#include "common/units.h"
#include "sensor_models/random.h"
#include "sim/scene.h"
#include "sim/scene_checks.h"
#include "sim/scene_placement.h"
#include "sim/scene_route.h"
#include "sim/scene_scatter.h"
#include "sim/scene_yaml.h"

#ifndef GALIO_SCENES_DIR
#define GALIO_SCENES_DIR "scenes"
#endif

namespace galio {
namespace {

constexpr double kCoord = 1e5;  // bound on coordinates [m]
constexpr double kSize = 1000;  // bound on object sizes [m]

// Fills a config struct through its VisitParams from one map of the scene file, so the
// struct's defaults and ranges are stated once.
class YamlParams {
 public:
  explicit YamlParams(SceneYaml* yaml) : yaml_(yaml) {}
  void Double(const std::string& key, double* value, const std::string& /*unit*/, double lo,
              double hi, const std::string& /*doc*/) {
    *value = yaml_->Double(key, *value, lo, hi);
  }

 private:
  SceneYaml* yaml_;
};

std::string Text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void ReadOrigin(SceneYaml y, GeodeticOrigin* origin) {
  origin->latitude = y.RequiredDouble("latitude_deg", -90, 90);
  origin->longitude = y.RequiredDouble("longitude_deg", -180, 180);
  origin->altitude = y.Double("altitude_m", 0, -1000, 10000);
  y.Finish();
}

void ReadExtent(SceneYaml y, Scene* scene) {
  scene->min_xy = y.RequiredVec2("min", -kCoord, kCoord);
  scene->max_xy = y.RequiredVec2("max", -kCoord, kCoord);
  y.Finish();
  if (!((scene->max_xy - scene->min_xy).array() >= 10.0).all()) {
    y.Fail("max", "must exceed min by at least 10 m on both axes");
  }
}

void ReadTerrain(SceneYaml y, Terrain* terrain) {
  terrain->cell_m = y.Double("cell_m", terrain->cell_m, 0.05, 10);
  terrain->grade = y.Vec2("grade", Eigen::Vector2d::Zero(), -0.2, 0.2);
  double steepest = terrain->grade.norm();
  for (SceneYaml w : y.List("waves")) {
    Terrain::Wave wave;
    wave.amplitude_m = w.RequiredDouble("amplitude_m", 0, 20);
    wave.wavelength_m = w.RequiredDouble("wavelength_m", 1, kCoord);
    wave.direction_deg = w.Double("direction_deg", 0, -360, 360);
    wave.phase_rad = w.Double("phase_rad", 0, -10, 10);
    w.Finish();
    steepest += 2 * M_PI * wave.amplitude_m / wave.wavelength_m;
    terrain->waves.push_back(wave);
  }
  // A car climbs 15 % at most with the controller's torque; keep well below.
  if (steepest > 0.15)
    y.Fail("waves", "the ground may get as steep as " + Text(steepest) + " > 0.15");
  for (SceneYaml b : y.List("bumps")) {
    Terrain::SpeedBump bump;
    bump.a = b.RequiredVec2("a", -kCoord, kCoord);
    bump.b = b.RequiredVec2("b", -kCoord, kCoord);
    bump.height_m = b.Double("height_m", bump.height_m, 0, 0.5);
    bump.width_m = b.Double("width_m", bump.width_m, 0.1, 20);
    b.Finish();
    if ((bump.b - bump.a).norm() < 0.5) b.Fail("b", "a speed bump must be at least 0.5 m long");
    terrain->bumps.push_back(bump);
  }
  y.Finish();
  const double z0 = terrain->Height(0, 0);
  if (std::abs(z0) > 0.01) {
    y.Fail("", "the ground at the route start (0, 0) is at " + Text(z0) +
                   " m, not 0: the ENU origin lies on the ground (waves need a zero there)");
  }
}

void ReadRoute(SceneYaml y, Scene* scene, SceneRules* rules) {
  Route& route = scene->route;
  route.closed = y.Bool("closed", true);
  route.speed_kmh = y.Double("speed_kmh", 20, 1, 120);
  RouteShape shape;
  YamlParams params(&y);
  shape.VisitParams(params);
  rules->VisitParams(params);
  const std::vector<Eigen::Vector2d> corners = y.Points("waypoints", 2, -kCoord, kCoord);
  y.Finish();
  if (shape.min_corner_radius_m > shape.corner_radius_m) {
    y.Fail("min_corner_radius_m", "exceeds corner_radius_m");
  }
  if (corners.front().norm() > 1e-9) {
    y.Fail("waypoints", "the first point must be [0, 0]: the route starts at the ENU origin");
  }
  route.waypoints =
      ShapeRoute(corners, route.closed, shape, y.file() + ": " + y.KeyPath("waypoints"));
}

void ReadBoxes(std::vector<SceneYaml> list, const Terrain& terrain, Scene* scene,
               SceneLabels* labels) {
  for (SceneYaml& y : list) {
    const std::string kind = y.RequiredString("kind");
    const Eigen::Vector2d center = y.RequiredVec2("center", -kCoord, kCoord);
    const Eigen::Vector3d size = y.RequiredVec3("size", 0.01, kSize);
    const double yaw = DegToRad(y.Double("yaw_deg", 0, -360, 360));
    const Material material = y.MaterialOf("material", Material::kConcrete);
    std::optional<double> base;
    if (y.Has("base_m")) base = y.Double("base_m", 0, -100, kSize);
    y.Finish();
    scene->boxes.push_back(PlaceBox(terrain, kind, center, size, yaw, material, base));
    labels->boxes.push_back(y.path());
  }
}

void ReadCylinders(std::vector<SceneYaml> list, const Terrain& terrain, Scene* scene,
                   SceneLabels* labels) {
  for (SceneYaml& y : list) {
    const std::string kind = y.RequiredString("kind");
    const Eigen::Vector2d base = y.RequiredVec2("base", -kCoord, kCoord);
    const double radius = y.RequiredDouble("radius_m", 0.01, kSize);
    const double height = y.RequiredDouble("height_m", 0.01, kSize);
    const Material material = y.MaterialOf("material", Material::kMetal);
    y.Finish();
    scene->cylinders.push_back(PlaceCylinder(terrain, kind, base, radius, height, material));
    labels->cylinders.push_back(y.path());
  }
}

void ReadTrees(std::vector<SceneYaml> list, const Terrain& terrain, Scene* scene,
               SceneLabels* labels) {
  for (SceneYaml& y : list) {
    const Eigen::Vector2d base = y.RequiredVec2("base", -kCoord, kCoord);
    const double trunk = y.Double("trunk_radius_m", 0.2, 0.02, 3);
    const Eigen::Vector3d radii = y.RequiredVec3("canopy_radii", 0.1, 30);
    const double center_z = y.RequiredDouble("canopy_center_z_m", 0.5, 60);
    const double mfp = y.Double("mean_free_path_m", 1.5, 0.05, 20);
    y.Finish();
    if (center_z - radii.z() < 0.3) {
      y.Fail("canopy_center_z_m", "the canopy reaches below 0.3 m above the ground");
    }
    scene->trees.push_back(PlaceTree(terrain, base, trunk, radii, center_z, mfp));
    labels->trees.push_back(y.path());
  }
}

}  // namespace

// A path beside the route from arc length from_m to to_m, offset_m to its left (< 0: right),
// every 5 m: a vehicle driving alongside the ego car in the next lane.
std::vector<Eigen::Vector2d> PathAlongRoute(SceneYaml y, const Route& route) {
  const double length = route.Length();
  const double from = y.RequiredDouble("from_m", 0, length);
  const double to = y.RequiredDouble("to_m", 0, length);
  const double offset = y.Double("offset_m", 3.5, -50, 50);
  y.Finish();
  if (to < from + 5) y.Fail("to_m", "must lie at least 5 m after from_m");
  std::vector<Eigen::Vector2d> path;
  const int steps = static_cast<int>(std::ceil((to - from) / 5.0));
  for (int i = 0; i <= steps; ++i) {
    const MoverPose p = AlongRoute(route, from + (to - from) * i / steps);
    const Eigen::Vector2d left(-std::sin(p.yaw_rad), std::cos(p.yaw_rad));
    const Eigen::Vector2d q = p.xy + offset * left;
    // Corners bunch the offset points up on their inner side: keep them apart.
    if (path.empty() || (q - path.back()).norm() >= 1.0) path.push_back(q);
  }
  return path;
}

void ReadMovers(std::vector<SceneYaml> list, Scene* scene) {
  for (SceneYaml& y : list) {
    MovingVehicle mover;
    mover.name = y.String("name", "mover" + std::to_string(scene->movers.size()));
    if (y.Has("along_route")) {
      if (y.Has("path")) y.Fail("path", "give either path or along_route, not both");
      mover.path = PathAlongRoute(y.Map("along_route"), scene->route);
    } else {
      mover.path = y.Points("path", 2, -kCoord, kCoord);
    }
    mover.start_time_s = y.Double("start_time_s", 0, 0, 1e5);
    mover.closed = y.Bool("closed", mover.closed);
    mover.speed_mps = y.Double("speed_mps", mover.speed_mps, 0, 40);
    mover.start_offset_m = y.Double("start_offset_m", 0, -kCoord, kCoord);
    mover.size = y.Vec3("size", mover.size, 0.1, 50);
    mover.material = y.MaterialOf("material", mover.material);
    y.Finish();
    for (size_t i = 1; i < mover.path.size(); ++i) {
      if ((mover.path[i] - mover.path[i - 1]).norm() < 0.5) {
        y.Fail("path", "point " + std::to_string(i) + " repeats the previous one");
      }
    }
    scene->movers.push_back(mover);
  }
}

namespace {

void ReadWater(std::vector<SceneYaml> list, Scene* scene) {
  for (SceneYaml& y : list) {
    WaterRegion water;
    water.polygon = y.Points("polygon", 3, -kCoord, kCoord);
    water.level_m = y.Double("level_m", water.level_m, -50, 50);
    y.Finish();
    double area2 = 0;  // shoelace formula, twice the signed area
    for (size_t i = 0; i < water.polygon.size(); ++i) {
      const Eigen::Vector2d& a = water.polygon[i];
      const Eigen::Vector2d& b = water.polygon[(i + 1) % water.polygon.size()];
      area2 += a.x() * b.y() - b.x() * a.y();
    }
    if (std::abs(area2) < 2.0) y.Fail("polygon", "encloses less than 1 m^2");
    scene->water.push_back(water);
  }
}

// A bare name means <ScenesDirectory()>/<name>.yaml; anything with a slash or a YAML extension
// is a path.
std::string SceneFile(const std::string& name_or_path) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(name_or_path).extension().string();
  const bool is_path =
      name_or_path.find('/') != std::string::npos || ext == ".yaml" || ext == ".yml";
  const std::string dir = ScenesDirectory();
  const std::string file = is_path ? name_or_path : dir + "/" + name_or_path + ".yaml";
  std::error_code ec;
  if (fs::is_regular_file(file, ec)) return file;
  std::string known;
  if (!is_path && fs::is_directory(dir, ec)) {
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.path().extension() != ".yaml") continue;
      known += (known.empty() ? "" : ", ") + entry.path().stem().string();
    }
  }
  throw ConfigError("scene '" + name_or_path + "': no file " + file +
                    (known.empty() ? "" : " (scenes in " + dir + ": " + known + ")"));
}

}  // namespace

std::string ScenesDirectory() {
  const char* env = std::getenv("GALIO_SCENES_DIR");
  if (env != nullptr && *env != '\0') return env;
  return GALIO_SCENES_DIR;
}

Scene LoadScene(const std::string& name_or_path, uint64_t seed) {
  const std::string file = SceneFile(name_or_path);
  SceneYaml root = SceneYaml::Load(file);
  Scene scene;
  scene.name = root.String("name", std::filesystem::path(file).stem().string());
  ReadOrigin(root.Map("origin"), &scene.origin);
  ReadExtent(root.Map("extent"), &scene);
  ReadTerrain(root.Map("terrain"), &scene.terrain);
  SceneRules rules;
  ReadRoute(root.Map("route"), &scene, &rules);
  const PolylineDistance route(scene.route.waypoints, scene.route.closed);

  SceneLabels labels;
  ReadBoxes(root.List("boxes"), scene.terrain, &scene, &labels);
  ReadCylinders(root.List("cylinders"), scene.terrain, &scene, &labels);
  ReadTrees(root.List("trees"), scene.terrain, &scene, &labels);
  ReadMovers(root.List("movers"), &scene);
  ReadWater(root.List("water"), &scene);

  // Seeded scatter, in file order from one stream.
  std::mt19937_64 rng(StreamSeed(seed, "scene"));
  ScatterLimits limits;
  limits.terrain = &scene.terrain;
  limits.route = &route;
  limits.min_xy = scene.min_xy;
  limits.max_xy = scene.max_xy;
  limits.clearance_m = rules.clearance_m;
  limits.canopy_free_height_m = rules.canopy_free_height_m;
  for (SceneYaml& row : root.List("rows")) ScatterRow(row, limits, rng, &scene, &labels);
  root.Finish();

  CheckScene(scene, labels, rules, route, file);
  return scene;
}

}  // namespace galio
