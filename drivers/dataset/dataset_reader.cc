#include "drivers/dataset/dataset_reader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/params.h"
#include "drivers/dataset/meta_checks.h"
#include "drivers/files/pcd_io.h"

namespace galio {
namespace {

// A dataset that cannot be read is bad input (exit 2), like a bad option.
[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw ConfigError(where + ": " + what);
}

}  // namespace

DatasetReader::DatasetReader(const std::string& dir) {
  info_.dir = dir;
  if (!std::filesystem::is_directory(dir)) Fail(dir, "not a dataset directory");
  ReadMeta();
  ReadImu();
  ReadIndex();
}

std::string DatasetReader::Path(const std::string& relative) const {
  return (std::filesystem::path(info_.dir) / relative).string();
}

DatasetInfo ParseDatasetMeta(const YAML::Node& meta, const std::string& path) {
  DatasetInfo info;
  try {
    info.scene = meta["scene"] ? meta["scene"].as<std::string>() : "";
    info.start_time_utc = meta["start_time_utc"] ? meta["start_time_utc"].as<std::string>() : "";
    if (meta["gravity_mps2"]) info.gravity_mps2 = meta["gravity_mps2"].as<double>();
    CheckMetaGravity(path, info.gravity_mps2);
    const YAML::Node ext = meta["extrinsics"];
    if (!ext || !ext["T_imu_lidar"]) Fail(path, "no extrinsics.T_imu_lidar");
    const auto t = ext["T_imu_lidar"]["translation"].as<std::vector<double>>();
    const auto q = ext["T_imu_lidar"]["quaternion_xyzw"].as<std::vector<double>>();
    if (t.size() != 3 || q.size() != 4) Fail(path, "extrinsics.T_imu_lidar is malformed");
    CheckMetaImuLidar(path, t, q);
    info.T_imu_lidar.linear() =
        Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
    info.T_imu_lidar.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
    if (!info.T_imu_lidar.translation().allFinite()) {
      Fail(path, "extrinsics.T_imu_lidar.translation is not 3 finite numbers");
    }
    if (ext["gnss_lever_arm_m"]) {
      const auto l = ext["gnss_lever_arm_m"].as<std::vector<double>>();
      if (l.size() != 3) Fail(path, "extrinsics.gnss_lever_arm_m is not 3 numbers");
      CheckMetaFinite(path, "extrinsics.gnss_lever_arm_m", l);
      info.gnss_lever_arm_m = Eigen::Vector3d(l[0], l[1], l[2]);
      if (!info.gnss_lever_arm_m.allFinite()) {
        Fail(path, "extrinsics.gnss_lever_arm_m is not 3 finite numbers");
      }
    }
    if (meta["origin"]) {
      DatasetOrigin o;
      o.latitude = meta["origin"]["latitude"].as<double>();
      o.longitude = meta["origin"]["longitude"].as<double>();
      o.altitude = meta["origin"]["altitude"].as<double>();
      if (meta["origin"]["start_road_height_m"]) {
        o.start_road_height_m = meta["origin"]["start_road_height_m"].as<double>();
      }
      CheckMetaFinite(path, "origin", {o.latitude, o.longitude, o.altitude, o.start_road_height_m});
      if (std::abs(o.latitude) > 90 || std::abs(o.longitude) > 180) {
        Fail(path, "origin latitude/longitude out of range");
      }
      info.origin = o;
    }
  } catch (const YAML::Exception& e) {
    Fail(path, std::string("malformed: ") + e.what());
  }
  return info;
}

void DatasetReader::ReadMeta() {
  const std::string path = Path("meta.yaml");
  YAML::Node meta;
  try {
    meta = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    Fail(path, e.what());
  }
  const std::string dir = info_.dir;
  info_ = ParseDatasetMeta(meta, path);
  info_.dir = dir;
}

void DatasetReader::ReadImu() {
  const std::string path = Path("imu.csv");
  std::ifstream in(path);
  if (!in) Fail(path, "cannot open");
  imu_ = ParseImuCsv(in, path, &dropped_rows_);
}

void DatasetReader::ReadIndex() {
  const std::string path = Path("lidar/index.csv");
  std::ifstream in(path);
  if (!in) Fail(path, "cannot open");
  scans_ = ParseScanIndex(in, path, &dropped_rows_);
}

LidarScan DatasetReader::LoadScan(size_t i) const {
  if (i >= scans_.size()) throw std::out_of_range("scan index out of range");
  LidarScan scan = ReadPcd(Path("lidar/" + scans_[i].file));
  scan.t_start = scans_[i].t_start;
  scan.t_end = scans_[i].t_end;
  return scan;
}

}  // namespace galio
