// Writes a simulated dataset (format in docs/formats.md, "The dataset folder"). Files go to a
// staging folder beside the target and are moved into place by Commit(), so a failed or interrupted
// run never leaves a half-written dataset under the requested name.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <memory>
#include <string>

#include "common/sensor_data.h"
#include "common/stamped_pose.h"
#include "drivers/files/staged_directory.h"

namespace galio {

// imu.csv's header and a row of it, and the header and a row of lidar/index.csv, as the
// writer formats them (each row ends in a newline). What a dataset holds is these values
// rounded: a closed-loop drive hands its estimator the same, so that its recording replays to
// the same estimate.
inline constexpr const char* kImuCsvHeader = "t,wx,wy,wz,ax,ay,az\n";
std::string ImuCsvRow(const ImuSample& s);
inline constexpr const char* kScanIndexHeader = "file,t_start,t_end\n";
std::string ScanIndexRow(const std::string& file, double t_start, double t_end);
// lidar/index.csv's file name of revolution `index`.
std::string ScanFileName(int index);
// meta.yaml's text for its content.
std::string MetaYamlText(const YAML::Node& meta);

class DatasetWriter {
 public:
  // Throws std::runtime_error when `out_dir` exists and is not empty (unless `overwrite`),
  // or when the staging folder cannot be created.
  DatasetWriter(const std::string& out_dir, bool overwrite, bool kitti);
  ~DatasetWriter();  // removes the staging folder unless committed
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  // Path of a file inside the staging folder (for images written by others).
  std::string StagedPath(const std::string& relative) const;

  void AddImu(const ImuSample& sample);
  void AddNmea(const std::string& sentences);
  // Scans must come in order; index is the revolution number.
  void AddScan(int index, const LidarScan& scan);
  void WriteGroundTruth(const Trajectory& truth);
  void WriteReferenceIns(const Trajectory& reference);
  void WriteMeta(const YAML::Node& meta);

  // Closes every file, checks it was written completely, and moves the dataset into place.
  void Commit();

 private:
  void CloseStreams();

  StagedDirectory staging_;
  bool kitti_;
  FILE* imu_ = nullptr;
  FILE* nmea_ = nullptr;
  FILE* lidar_index_ = nullptr;
  FILE* kitti_times_ = nullptr;
};

}  // namespace galio
