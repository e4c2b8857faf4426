#include "closed_loop/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "closed_loop/closed_loop_config.h"
#include "common/params.h"
#include "sensor_models/gnss/utc_time.h"

namespace galio {
namespace {

constexpr double kLongest = 1e5;  // [s] bound on times in a scenario

// The `set:` map as key=value assignments, each checked on a DriveConfig.
std::vector<std::string> ReadSets(const YAML::Node& set, const std::string& file,
                                  DriveConfig* config) {
  std::vector<std::string> sets;
  if (!set || set.IsNull()) return sets;  // absent (SceneYaml gives a null node then)
  if (!set.IsMap()) throw ConfigError(file + ": set: must be a map of parameter: value");
  ParamSet params = ParamSet::Of(config);
  for (const auto& entry : set) {
    const std::string key = entry.first.as<std::string>();
    if (!entry.second.IsScalar()) {
      throw ConfigError(file + ": set." + key + ": must be a single value");
    }
    const std::string value = entry.second.as<std::string>();
    try {
      params.Set(key, value);
    } catch (const ConfigError& e) {
      throw ConfigError(file + ": set." + key + ": " + e.what());
    }
    sets.push_back(key + "=" + value);
  }
  return sets;
}

DeviceFault ReadFault(SceneYaml y, DeviceFaultKind kind) {
  DeviceFault f;
  f.kind = kind;
  f.t0_s = y.RequiredDouble("t0_s", 0, kLongest);
  f.duration_s = kind == DeviceFaultKind::kImuBiasStep
                     ? y.Double("duration_s", 0, 0, kLongest)
                     : y.RequiredDouble("duration_s", 0.001, kLongest);
  switch (kind) {
    case DeviceFaultKind::kGpsJump:
      f.jump_m = y.RequiredDouble("jump_m", 0, 1e4);
      f.bearing_deg = y.Double("bearing_deg", 0, -360, 360);
      break;
    case DeviceFaultKind::kGpsRamp:
      f.ramp_mps = y.RequiredDouble("ramp_mps", 0, 100);
      f.ramp_max_m = y.Double("max_m", 1e4, 0, 1e4);
      f.bearing_deg = y.Double("bearing_deg", 0, -360, 360);
      break;
    case DeviceFaultKind::kLidarPacketLoss:
      f.loss_probability = y.RequiredDouble("probability", 0, 1);
      break;
    case DeviceFaultKind::kImuBiasStep:
      f.gyro_step_dps = y.Vec3("gyro_dps", Eigen::Vector3d::Zero(), -100, 100);
      f.accel_step_mps2 = y.Vec3("accel_mps2", Eigen::Vector3d::Zero(), -50, 50);
      break;
    default:
      break;
  }
  y.Finish();
  return f;
}

ExtrinsicError ReadExtrinsicError(SceneYaml y) {
  ExtrinsicError e;
  e.rotation_deg = y.RequiredDouble("rotation_deg", -30, 30);
  const std::string axis = y.String("axis", "yaw");
  if (axis == "roll") {
    e.axis = ErrorAxis::kRoll;
  } else if (axis == "pitch") {
    e.axis = ErrorAxis::kPitch;
  } else if (axis != "yaw") {
    y.Fail("axis", "'" + axis + "' is not roll, pitch or yaw");
  }
  e.lever_m = y.Vec3("lever_m", Eigen::Vector3d::Zero(), -5, 5);
  y.Finish();
  return e;
}

void ReadFaults(std::vector<SceneYaml> list, Scenario* s) {
  for (SceneYaml& y : list) {
    const std::string type = y.RequiredString("type");
    if (type == "extrinsic_error") {
      if (s->extrinsic_error) y.Fail("type", "a second extrinsic_error");
      s->extrinsic_error = ReadExtrinsicError(y);
      continue;
    }
    DeviceFaultKind kind;
    if (!DeviceFaultFromName(type, &kind)) {
      y.Fail("type", "'" + type +
                         "' is not a fault (gps_outage, gps_jump, gps_ramp, gps_no_fix, "
                         "lidar_blackout, lidar_packet_loss, imu_gap, imu_bias_step, "
                         "extrinsic_error)");
    }
    s->faults.push_back(ReadFault(y, kind));
  }
}

PassCriteria ReadPass(SceneYaml y) {
  PassCriteria p;
  const auto flag = [&y](const char* key, std::optional<bool>* out) {
    if (y.Has(key)) *out = y.Bool(key, false);
  };
  const auto limit = [&y](const char* key, double hi, std::optional<double>* out) {
    if (y.Has(key)) *out = y.Double(key, 0, 0, hi);
  };
  flag("completes", &p.completes);
  flag("safe_stop", &p.safe_stop);
  flag("no_collision", &p.no_collision);
  flag("detects_faults", &p.detects_faults);
  limit("cross_track_max_m", 100, &p.cross_track_max_m);
  limit("cross_track_mean_m", 100, &p.cross_track_mean_m);
  limit("localization_max_m", 1e4, &p.localization_max_m);
  limit("route_fraction_min", 1, &p.route_fraction_min);
  limit("clearance_min_m", 100, &p.clearance_min_m);
  y.Finish();
  return p;
}

// How long the drive lasts at most: its duration, or the whole route at half the cruise speed
// (VehicleSim's own bound).
double DriveEnd(const Scenario& s, const DriveConfig& config, const Scene& scene) {
  if (s.duration_s > 0) return s.duration_s;
  const double kmh =
      config.sim.vehicle.speed_kmh > 0 ? config.sim.vehicle.speed_kmh : scene.route.speed_kmh;
  return config.sim.vehicle.static_start_s + 2.0 * scene.route.Length() / (kmh / 3.6);
}

void CheckFaultTimes(const Scenario& s, const DriveConfig& config, const Scene& scene,
                     SceneYaml* root) {
  const double end = DriveEnd(s, config, scene);
  for (size_t i = 0; i < s.faults.size(); ++i) {
    const DeviceFault& f = s.faults[i];
    const std::string key = "faults[" + std::to_string(i) + "].";
    if (f.t0_s >= end) {
      root->Fail(key + "t0_s", "the fault starts at " + std::to_string(f.t0_s) +
                                   " s, after the drive's end (" + std::to_string(end) + " s)");
    }
    if (s.duration_s > 0 && f.t0_s + f.duration_s > s.duration_s) {
      root->Fail(key + "duration_s", "the fault lasts past the drive's end (duration_s " +
                                         std::to_string(s.duration_s) + " s)");
    }
  }
}

}  // namespace

Scene ScenarioScene(const Scenario& s, uint64_t scene_seed) {
  Scene scene = LoadScene(s.scene, scene_seed > 0 ? scene_seed : s.seed);
  ReadMovers(s.traffic, &scene);
  if (s.laps > 1) {
    if (!scene.route.closed) {
      throw ConfigError(s.file + ": laps: the route of scene '" + scene.name +
                        "' does not return to its start");
    }
    const std::vector<Eigen::Vector2d> lap = scene.route.waypoints;
    for (int i = 1; i < s.laps; ++i) {
      scene.route.waypoints.insert(scene.route.waypoints.end(), lap.begin(), lap.end());
    }
  }
  scene.route.speed_zones = s.speed_profile;
  return scene;
}

Scenario LoadScenario(const std::string& file) {
  SceneYaml root = SceneYaml::Load(file);
  Scenario s;
  s.file = file;
  s.name = root.String("name", std::filesystem::path(file).stem().string());
  s.description = root.String("description", "");
  s.scene = root.RequiredString("scene");
  s.seed = static_cast<uint64_t>(root.Double("seed", 1, 0, 4e9));
  s.duration_s = root.Double("duration_s", 0, 0, kLongest);
  if (root.Has("laps") && s.duration_s > 0) root.Fail("laps", "give duration_s or laps, not both");
  s.laps = static_cast<int>(root.Double("laps", 1, 1, 20));
  DriveConfig config;
  s.sets = ReadSets(root.Raw("set"), file, &config);
  const std::string start = root.String("start_time_utc", "");
  if (!start.empty()) {
    try {
      ParseIso8601Utc(start);
    } catch (const std::exception& e) {
      root.Fail("start_time_utc", e.what());
    }
    s.sets.push_back("sim.start_time_utc=" + start);
  }
  const double speed = root.Double("speed_kmh", 0, 0, 60);
  if (speed > 0) {
    s.sets.push_back("sim.vehicle.speed_kmh=" + std::to_string(speed));
    config.sim.vehicle.speed_kmh = speed;
  }
  for (SceneYaml& z : root.List("speed_profile")) {
    SpeedZone zone;
    zone.from_m = z.RequiredDouble("from_m", 0, 1e6);
    zone.to_m = z.RequiredDouble("to_m", 0, 1e6);
    zone.speed_kmh = z.RequiredDouble("speed_kmh", 1, 60);
    z.Finish();
    if (zone.to_m <= zone.from_m) z.Fail("to_m", "must lie after from_m");
    s.speed_profile.push_back(zone);
  }
  s.traffic = root.List("traffic");
  ReadFaults(root.List("faults"), &s);
  s.pass = ReadPass(root.Map("pass"));
  root.Finish();
  // The scene with the traffic, so that bad traffic is an error now, not in the drive.
  const Scene scene = ScenarioScene(s);
  CheckFaultTimes(s, config, scene, &root);
  return s;
}

}  // namespace galio
