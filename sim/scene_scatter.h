// Seeded scatter generators of a scene file: `rows:` of trees, poles, parked trucks or
// container stacks along a segment, with random spacing jitter, gaps and sizes. The random
// draws come from one generator in file order, so a file and a seed give one placement.
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "sim/scene.h"
#include "sim/scene_clearance.h"
#include "sim/scene_yaml.h"

namespace galio {

// What a generated object must respect.
struct ScatterLimits {
  const Terrain* terrain = nullptr;
  const PolylineDistance* route = nullptr;
  Eigen::Vector2d min_xy = Eigen::Vector2d::Zero();  // scene extent [m]
  Eigen::Vector2d max_xy = Eigen::Vector2d::Zero();
  double clearance_m = 3.0;           // from the route centre line to any object [m]
  double canopy_free_height_m = 4.5;  // canopy above this height may overhang the route [m]
};

// For each object of a scene, the file key it came from ("boxes[3]", "rows[1]"), so a check
// that fails later can name it.
struct SceneLabels {
  std::vector<std::string> boxes, cylinders, trees;
};

// Appends the objects of one `rows:` entry. A row whose nominal slots (before jitter, with the
// largest sizes) come within the clearance of the route or leave the extent is a ConfigError
// naming the row, whatever the seed; a jittered object that would come too close falls back
// to its nominal slot.
void ScatterRow(SceneYaml& row, const ScatterLimits& limits, std::mt19937_64& rng, Scene* scene,
                SceneLabels* labels);

}  // namespace galio
