#include "apps/gps_input.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>

#include "drivers/gnss/gnss_log_reader.h"
#include "sensor_models/gnss/utc_time.h"

namespace galio {

GpsInput ReadGpsInput(const DatasetReader& dataset) {
  const std::string path = dataset.Path("gnss.nmea");
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("'" + path + "' is missing: the dataset has no GPS (use --no-gps)");
  }
  if (dataset.info().start_time_utc.empty()) {
    throw std::runtime_error("'" + dataset.Path("meta.yaml") +
                             "' has no start_time_utc to put the GPS fixes on the dataset clock");
  }
  GpsInput in;
  const GnssLog log = DecodeGnssLog(path, ParseIso8601Utc(dataset.info().start_time_utc));
  in.counters = log.counters;
  for (const GnssFix& fix : log.fixes) {
    if (fix.mode >= 2) in.fixes.push_back(fix);  // with a position (2D or 3D), as ReadGnssLog
  }
  if (in.fixes.empty()) throw std::runtime_error("'" + path + "' holds no GPS fix");
  std::sort(in.fixes.begin(), in.fixes.end(),
            [](const GnssFix& a, const GnssFix& b) { return a.t < b.t; });
  if (dataset.info().origin) {
    in.origin = *dataset.info().origin;
    in.origin_from_dataset = true;
  } else {
    const GnssFix& f = in.fixes.front();
    in.origin = {f.latitude, f.longitude, f.altitude_msl + f.geoid_separation};
  }
  return in;
}

std::string GnssSkippedText(const GnssDecodeCounters& c) {
  const GnssFramerCounters& f = c.framer;
  const std::pair<uint64_t, const char*> parts[] = {
      {f.garbage_bytes, "bytes outside any sentence or frame"},
      {f.nmea_bad_checksum, "NMEA sentences with a wrong checksum"},
      {f.nmea_malformed, "NMEA lines without a checksum"},
      {f.nmea_truncated, "NMEA sentences cut short"},
      {f.nmea_overlong, "NMEA lines too long"},
      {c.nmea_malformed, "NMEA sentences with malformed fields"},
      {f.ubx_bad_checksum, "UBX frames with a wrong checksum"},
      {f.ubx_truncated, "UBX frames cut short"},
      {f.ubx_overlong, "UBX frames too long"},
      {c.ubx_malformed, "UBX messages of the wrong length"}};
  std::string text;
  for (const auto& [count, what] : parts) {
    if (count == 0) continue;
    text += (text.empty() ? "" : ", ") + std::to_string(count) + " " + what;
  }
  return text;
}

std::optional<double> ImuHeightAboveRoad(const LidarScan& scan,
                                         const Eigen::Isometry3d& T_imu_lidar,
                                         const FeatureExtractionConfig& config) {
  FeatureExtractor extractor(config);
  const ScanFeatures f = extractor.Extract(scan);
  if (!f.ground_plane.valid) return std::nullopt;
  const Eigen::Vector3d imu_in_lidar = T_imu_lidar.inverse().translation();
  return f.ground_plane.normal.dot(imu_in_lidar) + f.ground_plane.offset;
}

}  // namespace galio
