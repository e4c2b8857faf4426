// Consistency checks of a loaded scene: nothing stands on the route, everything lies on the
// ground that exists, moving vehicles keep clear of the ego route and of static objects.
// A failure is a ConfigError naming the file and the object's key, so a scene file's mistake
// shows when it is loaded rather than as a crash in the middle of a simulation.
#pragma once

#include <string>

#include "sim/scene.h"
#include "sim/scene_clearance.h"
#include "sim/scene_scatter.h"

namespace galio {

struct SceneRules {
  double clearance_m = 3.0;           // route centre line to any static object [m]
  double canopy_free_height_m = 4.5;  // canopies above this height may overhang the route [m]
  double mover_clearance_m = 2.0;     // route centre line to a mover's side [m]
  double mover_object_gap_m = 0.2;    // a mover's side to a static object [m]

  template <class V>
  void VisitParams(V& v) {
    v.Double("clearance_m", &clearance_m, "m", 0, 20, "route centre line to any static object");
    v.Double("canopy_free_height_m", &canopy_free_height_m, "m", 0, 30,
             "canopy above this height may overhang the route");
    v.Double("mover_clearance_m", &mover_clearance_m, "m", 0, 20,
             "route centre line to a moving vehicle's side");
    v.Double("mover_object_gap_m", &mover_object_gap_m, "m", 0, 5,
             "moving vehicle's side to a static object");
  }
};

// Throws ConfigError "<file>: <label>: <problem>" for the first violation found.
void CheckScene(const Scene& scene, const SceneLabels& labels, const SceneRules& rules,
                const PolylineDistance& route, const std::string& file);

}  // namespace galio
