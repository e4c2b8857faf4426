// A closed-loop scenario file (scenarios/*.yaml; format in scenarios/README.md): the drive
// (scene, seed, start time, duration or laps of the route, speed), traffic added to the scene,
// timed device faults, parameter overrides, and the criteria the drive must meet.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "closed_loop/closed_loop_config.h"
#include "sim/device_faults.h"
#include "sim/scene.h"
#include "sim/scene_yaml.h"

namespace galio {

// What the drive must show; every criterion given is checked, the others are not.
struct PassCriteria {
  std::optional<bool> completes;     // reached the end of the route (or the duration)
  std::optional<bool> safe_stop;     // braked to a safe stop (true: the scenario expects one)
  std::optional<bool> no_collision;  // the car's footprint never touched an obstacle
  std::optional<double> cross_track_max_m, cross_track_mean_m;
  std::optional<double> localization_max_m;  // what the controller got against the truth
  std::optional<double> route_fraction_min;
  std::optional<double> clearance_min_m;  // closest approach to any obstacle at least this
  std::optional<bool> detects_faults;     // every device fault shows in the estimator's events
};

struct Scenario {
  std::string file;  // where it was read from
  std::string name;  // the file's stem unless given
  std::string description;
  std::string scene = "industrial";
  uint64_t seed = 1;
  double duration_s = 0;  // 0: `laps` times the whole route
  int laps = 1;
  // Parameter overrides as key=value (sim.*, estimator.*, closed_loop.*): start_time_utc and
  // speed_kmh become sim.start_time_utc and sim.vehicle.speed_kmh.
  std::vector<std::string> sets;
  std::vector<SpeedZone> speed_profile;  // slower stretches of the route
  std::vector<SceneYaml> traffic;        // `movers:` entries added to the scene (sim/scene_yaml.h)
  std::vector<DeviceFault> faults;
  std::optional<ExtrinsicError> extrinsic_error;
  PassCriteria pass;
};

// The scenario's scene: loaded with its seed, the traffic added and the route repeated for
// its laps. Throws ConfigError naming the file and key for bad traffic.
// `scene_seed`: the world's random details (0: the scenario's seed).
Scene ScenarioScene(const Scenario& scenario, uint64_t scene_seed = 0);

// Reads and checks a scenario file. Throws ConfigError "<file>: <key path>: <problem>" for a
// missing file, a YAML error, an unknown key, a value out of range or a fault outside the
// drive (its start after duration_s).
Scenario LoadScenario(const std::string& file);

}  // namespace galio
