// Reads a galio dataset folder (format in docs/formats.md, "The dataset folder"): metadata and IMU
// up front, LiDAR revolutions one at a time so a long drive never sits in memory whole.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "common/run_events.h"
#include "common/sensor_data.h"
#include "common/units.h"
#include "drivers/dataset/dataset_tables.h"

namespace galio {

struct DatasetOrigin {
  double latitude = 0, longitude = 0, altitude = 0;  // [deg, deg, m ellipsoidal]
  // The road's ENU height under the drive's start [m]: 0 when the drive starts at the origin
  // (a session starting elsewhere on a surveyed site declares it).
  double start_road_height_m = 0;
};

struct DatasetInfo {
  std::string dir;
  std::string scene;
  std::string start_time_utc;
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
  Eigen::Vector3d gnss_lever_arm_m = Eigen::Vector3d::Zero();
  std::optional<DatasetOrigin> origin;  // absent for recordings without a declared origin
  double gravity_mps2 = kWorldGravity;
};

// meta.yaml's content (already loaded), checked; `path` names it in messages. Throws
// ConfigError like DatasetReader. The result's `dir` is empty.
DatasetInfo ParseDatasetMeta(const YAML::Node& meta, const std::string& path);

class DatasetReader {
 public:
  // Reads meta.yaml, imu.csv and lidar/index.csv. Throws ConfigError (bad input) naming the
  // file, line and field for anything missing or malformed; rows it may drop (dataset_tables.h)
  // are in dropped_rows().
  explicit DatasetReader(const std::string& dir);

  const DatasetInfo& info() const { return info_; }
  const std::vector<ImuSample>& imu() const { return imu_; }
  const std::vector<ScanIndexEntry>& scans() const { return scans_; }
  // Rows of imu.csv and index.csv dropped as duplicates or invalid readings, as events.
  const std::vector<RunEvent>& dropped_rows() const { return dropped_rows_; }
  // Loads revolution i with t_start/t_end from the index. Throws std::runtime_error naming
  // the file for a PCD that cannot be read (pcd_io.h); its points are as stored.
  LidarScan LoadScan(size_t i) const;
  std::string Path(const std::string& relative) const;

 private:
  void ReadMeta();
  void ReadImu();
  void ReadIndex();

  DatasetInfo info_;
  std::vector<ImuSample> imu_;
  std::vector<ScanIndexEntry> scans_;
  std::vector<RunEvent> dropped_rows_;
};

}  // namespace galio
