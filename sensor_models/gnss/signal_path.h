// How a satellite's signal reaches the antenna through a world of buildings: directly (line of
// sight), by one specular reflection off a vertical facade (NLOS), or not at all.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "sensor_models/ray_query.h"

namespace galio {

struct SignalPathOptions {
  double los_distance_m = 2000;      // obstacles farther than this are ignored
  bool nlos = true;                  // look for reflections when the direct path is blocked
  double nlos_max_distance_m = 100;  // farthest reflecting facade considered
  double facade_max_tilt_deg = 15;   // a reflector's normal is at most this far from horizontal
  int search_directions = 24;        // candidate facade orientations tried per satellite
};

struct SignalPath {
  enum class Kind { kBlocked, kDirect, kReflected };
  Kind kind = Kind::kBlocked;
  double extra_range_m = 0;         // reflected path minus direct path [m]
  double reflector_distance_m = 0;  // antenna to reflection point [m]
};

// Traces the signal from the satellite in unit ENU direction `to_satellite` (antenna to
// satellite) to the antenna at `antenna_enu` at time t. Among all facades that mirror the
// signal to the antenna with a clear path to the satellite, the shortest detour wins (a
// receiver locks on the earliest strong correlation peak). `key` seeds the world's per-ray
// randomness so the result is a pure function of the inputs.
SignalPath TraceSignal(const RayQuery& world, const Eigen::Vector3d& antenna_enu,
                       const Eigen::Vector3d& to_satellite, double t,
                       const SignalPathOptions& options, uint64_t key);

}  // namespace galio
