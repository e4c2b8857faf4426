#include "sim/dataset_writer.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "drivers/files/pcd_io.h"
#include "drivers/files/tum_io.h"

namespace galio {
namespace fs = std::filesystem;
namespace {

FILE* OpenOrThrow(const std::string& path, const char* mode) {
  FILE* f = std::fopen(path.c_str(), mode);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  return f;
}

void CloseOrThrow(FILE** f, const std::string& what) {
  if (!*f) return;
  const bool ok = std::ferror(*f) == 0;
  const bool closed = std::fclose(*f) == 0;
  *f = nullptr;
  if (!ok || !closed) throw std::runtime_error("write failed for " + what + " (disk full?)");
}

std::string SixDigits(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d", index);
  return name;
}

}  // namespace

DatasetWriter::DatasetWriter(const std::string& out_dir, bool overwrite, bool kitti)
    : out_dir_(out_dir), overwrite_(overwrite), kitti_(kitti) {
  if (out_dir.empty()) throw std::runtime_error("no output directory given");
  std::error_code ec;
  if (fs::exists(out_dir, ec)) {
    if (!fs::is_directory(out_dir, ec)) {
      throw std::runtime_error("output '" + out_dir + "' exists and is not a directory");
    }
    if (!overwrite && !fs::is_empty(out_dir, ec)) {
      throw std::runtime_error("output directory '" + out_dir +
                               "' is not empty (pass --overwrite to replace it)");
    }
  }
  const fs::path target = fs::absolute(out_dir).lexically_normal();
  const fs::path parent = target.parent_path();
  fs::create_directories(parent, ec);
  staging_dir_ = (parent / (target.filename().string() + ".partial-" +
                            std::to_string(static_cast<long>(::getpid()))))
                     .string();
  fs::remove_all(staging_dir_, ec);
  if (!fs::create_directories(fs::path(staging_dir_) / "lidar", ec) || ec) {
    throw std::runtime_error("cannot create output directory '" + out_dir +
                             "': " + (ec ? ec.message() : std::string("permission denied")));
  }
  if (kitti_) fs::create_directories(fs::path(staging_dir_) / "kitti" / "velodyne");

  imu_ = OpenOrThrow(StagedPath("imu.csv"), "w");
  std::fprintf(imu_, "t,wx,wy,wz,ax,ay,az\n");
  nmea_ = OpenOrThrow(StagedPath("gnss.nmea"), "wb");
  lidar_index_ = OpenOrThrow(StagedPath("lidar/index.csv"), "w");
  std::fprintf(lidar_index_, "file,t_start,t_end\n");
  if (kitti_) kitti_times_ = OpenOrThrow(StagedPath("kitti/times.txt"), "w");
}

DatasetWriter::~DatasetWriter() {
  for (FILE* f : {imu_, nmea_, lidar_index_, kitti_times_}) {
    if (f) std::fclose(f);
  }
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_dir_, ec);
  }
}

std::string DatasetWriter::StagedPath(const std::string& relative) const {
  return (fs::path(staging_dir_) / relative).string();
}

void DatasetWriter::AddImu(const ImuSample& s) {
  std::fprintf(imu_, "%.6f,%.9f,%.9f,%.9f,%.8f,%.8f,%.8f\n", s.t, s.gyro.x(), s.gyro.y(),
               s.gyro.z(), s.accel.x(), s.accel.y(), s.accel.z());
}

void DatasetWriter::AddNmea(const std::string& sentences) {
  std::fwrite(sentences.data(), 1, sentences.size(), nmea_);
}

void DatasetWriter::AddScan(int index, const LidarScan& scan) {
  const std::string name = SixDigits(index) + ".pcd";
  WritePcd(StagedPath("lidar/" + name), scan);
  std::fprintf(lidar_index_, "%s,%.9f,%.9f\n", name.c_str(), scan.t_start, scan.t_end);
  if (kitti_) {
    // KITTI odometry layout: float32 x, y, z, reflectance in [0, 1]; one time per scan.
    std::vector<float> data;
    data.reserve(scan.points.size() * 4);
    for (const LidarPoint& p : scan.points) {
      data.insert(data.end(), {p.x, p.y, p.z, p.intensity / 255.0f});
    }
    FILE* f = OpenOrThrow(StagedPath("kitti/velodyne/" + SixDigits(index) + ".bin"), "wb");
    std::fwrite(data.data(), sizeof(float), data.size(), f);
    CloseOrThrow(&f, "KITTI scan " + SixDigits(index));
    std::fprintf(kitti_times_, "%.6e\n", scan.t_start);
  }
}

void DatasetWriter::WriteGroundTruth(const Trajectory& truth) {
  WriteTum(StagedPath("ground_truth.tum"), truth);
}

void DatasetWriter::WriteReferenceIns(const Trajectory& reference) {
  WriteTum(StagedPath("reference_ins.tum"), reference);
}

void DatasetWriter::WriteMeta(const YAML::Node& meta) {
  std::ofstream out(StagedPath("meta.yaml"));
  YAML::Emitter emitter;
  emitter.SetDoublePrecision(12);
  emitter << meta;
  out << "# galio simulated dataset; format: README.md, section 'Dataset format'\n"
      << emitter.c_str() << "\n";
  if (!out) throw std::runtime_error("write failed for meta.yaml");
}

void DatasetWriter::CloseStreams() {
  CloseOrThrow(&imu_, "imu.csv");
  CloseOrThrow(&nmea_, "gnss.nmea");
  CloseOrThrow(&lidar_index_, "lidar/index.csv");
  CloseOrThrow(&kitti_times_, "kitti/times.txt");
}

void DatasetWriter::Commit() {
  CloseStreams();
  std::error_code ec;
  const std::string old_dir = staging_dir_ + ".old";
  if (fs::exists(out_dir_, ec)) {
    // Only an empty folder or an explicit --overwrite gets here (checked at construction).
    fs::rename(out_dir_, old_dir, ec);
    if (ec) throw std::runtime_error("cannot replace '" + out_dir_ + "': " + ec.message());
  }
  fs::rename(staging_dir_, out_dir_, ec);
  if (ec) throw std::runtime_error("cannot move dataset to '" + out_dir_ + "': " + ec.message());
  committed_ = true;
  fs::remove_all(old_dir, ec);
}

}  // namespace galio
