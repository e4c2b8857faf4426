#include "sim/dataset_writer.h"

#include <fstream>
#include <stdexcept>
#include <vector>

#include "drivers/files/file_output.h"
#include "drivers/files/pcd_io.h"
#include "drivers/files/tum_io.h"

namespace galio {
namespace {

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

std::string ImuCsvRow(const ImuSample& s) {
  char row[512];
  std::snprintf(row, sizeof(row), "%.6f,%.9f,%.9f,%.9f,%.8f,%.8f,%.8f\n", s.t, s.gyro.x(),
                s.gyro.y(), s.gyro.z(), s.accel.x(), s.accel.y(), s.accel.z());
  return row;
}

std::string ScanIndexRow(const std::string& file, double t_start, double t_end) {
  char times[96];
  std::snprintf(times, sizeof(times), ",%.9f,%.9f\n", t_start, t_end);
  return file + times;
}

std::string ScanFileName(int index) { return SixDigits(index) + ".pcd"; }

DatasetWriter::DatasetWriter(const std::string& out_dir, bool overwrite, bool kitti)
    : staging_(out_dir, overwrite), kitti_(kitti) {
  staging_.CreateSubdirectory("lidar");
  if (kitti_) staging_.CreateSubdirectory("kitti/velodyne");

  imu_ = OpenOrThrow(StagedPath("imu.csv"), "w");
  std::fputs(kImuCsvHeader, imu_);
  nmea_ = OpenOrThrow(StagedPath("gnss.nmea"), "wb");
  lidar_index_ = OpenOrThrow(StagedPath("lidar/index.csv"), "w");
  std::fputs(kScanIndexHeader, lidar_index_);
  if (kitti_) kitti_times_ = OpenOrThrow(StagedPath("kitti/times.txt"), "w");
}

DatasetWriter::~DatasetWriter() {
  for (FILE* f : {imu_, nmea_, lidar_index_, kitti_times_}) {
    if (f) std::fclose(f);
  }
}

std::string DatasetWriter::StagedPath(const std::string& relative) const {
  return staging_.Path(relative);
}

void DatasetWriter::AddImu(const ImuSample& s) { std::fputs(ImuCsvRow(s).c_str(), imu_); }

void DatasetWriter::AddNmea(const std::string& sentences) {
  std::fwrite(sentences.data(), 1, sentences.size(), nmea_);
}

void DatasetWriter::AddScan(int index, const LidarScan& scan) {
  const std::string name = ScanFileName(index);
  WritePcd(StagedPath("lidar/" + name), scan);
  std::fputs(ScanIndexRow(name, scan.t_start, scan.t_end).c_str(), lidar_index_);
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

std::string MetaYamlText(const YAML::Node& meta) {
  YAML::Emitter emitter;
  emitter.SetDoublePrecision(12);
  emitter << meta;
  return std::string("# galio simulated dataset; format: docs/formats.md, 'The dataset folder'\n") +
         emitter.c_str() + "\n";
}

void DatasetWriter::WriteMeta(const YAML::Node& meta) {
  std::ofstream out(StagedPath("meta.yaml"));
  out << MetaYamlText(meta);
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
  staging_.Commit();
}

}  // namespace galio
