// The dataset of a drive simulated step by step (sim/drive_session.h), written as it goes: the
// same folder `galio simulate` writes for a drive (imu.csv, gnss.nmea, lidar/, ground_truth.tum,
// reference_ins.tum, meta.yaml), so `galio estimate` replays it. Staged: nothing appears under
// the folder's name unless Finish() completes.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>

#include "sensor_models/gnss/fix_error_stats.h"
#include "sim/dataset_writer.h"
#include "sim/drive_session.h"
#include "sim/simulation.h"

namespace galio {

class DriveRecorder {
 public:
  // Throws std::runtime_error when `dir` exists and is not empty (unless `overwrite`).
  DriveRecorder(const std::string& dir, bool overwrite);

  void AddImu(const ImuSample& sample);
  void AddGnss(const GnssEpochRecord& epoch);
  // Revolutions in order, k the revolution number.
  void AddScan(int k, const LidarScan& scan);
  // The truth files and meta.yaml (with `extra` merged in under its own keys), then the
  // dataset moves into place. The session's drive must have ended. meta.yaml declares
  // T_imu_lidar (the estimator's to use: the session's own unless a test gives a wrong one).
  void Finish(const DriveSession& session, const Scene& scene, const SimConfig& config,
              uint64_t seed, const Eigen::Isometry3d& T_imu_lidar, const YAML::Node& extra);

 private:
  DatasetWriter writer_;
  SimulationSummary summary_;
  FixErrorStats fix_errors_;
};

}  // namespace galio
