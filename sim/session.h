// A session: one drive through a world that other drives share. Sessions of one map are the
// same world (its scene seed) driven at other times (sim.start_time_utc: other satellites,
// independent receiver errors), from other places on the route, among other traffic, with
// independent sensor noise (the run's seed). The defaults leave a drive as it was: the world
// from the run's seed, the route from its first waypoint, the traffic as the scene has it.
#pragma once

#include <cstdint>

#include "sim/scene.h"

namespace galio {

struct SessionConfig {
  int scene_seed = 0;            // the world's random details; 0: the run's seed
  double route_start_m = 0;      // [m] arc length along the route where the drive starts
  bool shuffle_traffic = false;  // the scene's movers at other places and speeds (from the seed)

  template <class V>
  void VisitParams(V& v) {
    v.Int("scene_seed", &scene_seed, "", 0, 2000000000,
          "seed of the world's random details (0: the run's seed, which also sets the noise)");
    v.Double("route_start_m", &route_start_m, "m", 0, 1e6,
             "the drive starts this far along the route (a closed route is driven round to here)");
    v.Bool("shuffle_traffic", &shuffle_traffic,
           "the moving vehicles start at other places and speeds, drawn from the run's seed");
  }
};

// The seed the scene is loaded with.
uint64_t SceneSeed(const SessionConfig& session, uint64_t seed);

// The scene as this session drives it: the route begins route_start_m along it (a closed
// route, laps included, comes back round to there; an open one ends where it ended), its speed
// zones moved with it, and the traffic shuffled when asked, from `seed`. Throws ConfigError
// when route_start_m is not on the route.
Scene SessionScene(Scene scene, const SessionConfig& session, uint64_t seed);

}  // namespace galio
