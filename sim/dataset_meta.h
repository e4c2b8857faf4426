// What a simulated dataset holds besides the sensors' data: the truth sampled at its rate, the
// GNSS/INS reference solution, and meta.yaml. Shared by `galio simulate` and the closed loop's
// recorder, so that both write the same dataset of a drive.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cstdint>

#include "common/stamped_pose.h"
#include "estimator/spline/se3_spline.h"
#include "sim/scene.h"
#include "sim/simulation.h"
#include "sim/simulation_config.h"

namespace galio {

// The spline's poses at every whole multiple of 1 / rate_hz inside its valid range.
Trajectory SampleTruth(const Se3Spline& spline, double rate_hz);

// The truth plus a first-order Gauss-Markov error per axis: a GNSS/INS reference solution.
Trajectory ReferenceIns(const Se3Spline& spline, const ReferenceInsConfig& config, uint64_t seed);

// Where the dataset came from.
struct DatasetMetaSource {
  const Scene& scene;
  const SimConfig& config;
  uint64_t seed = 0;
  double lidar_period_s = 0.1;  // [s]
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
  bool device_streams = false;  // with the devices' byte streams (their section below)
  YAML::Node device_streams_section;
};

// meta.yaml (docs/formats.md, "The dataset folder"): what was written, and how.
YAML::Node DatasetMeta(const DatasetMetaSource& source, const SimulationSummary& summary);

}  // namespace galio
