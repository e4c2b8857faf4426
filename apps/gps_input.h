// GPS input of a run: a dataset's gnss.nmea read back into fixes on the dataset clock, and the
// ENU origin (the dataset's declared one, else the first valid fix).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/sensor_data.h"
#include "drivers/dataset/dataset_reader.h"
#include "drivers/gnss/gnss_stream_decoder.h"
#include "estimator/frontend/feature_extraction.h"

namespace galio {

struct GpsInput {
  std::vector<GnssFix> fixes;        // every epoch with a position
  DatasetOrigin origin;              // the ENU origin
  bool origin_from_dataset = false;  // false: the first valid fix
  GnssDecodeCounters counters;       // what the decoder read and skipped
};

// Throws std::runtime_error naming the file when it is missing or holds no fix.
GpsInput ReadGpsInput(const DatasetReader& dataset);

// What the decoder skipped in the log (bytes outside any sentence or frame, sentences and frames
// cut short or failing their checksum, messages with wrong fields), in words; empty when nothing.
// A noisy serial line leaves such bytes between the sentences: the fixes are still all read, but
// the run says so (an event), since it may also have cost fixes.
std::string GnssSkippedText(const GnssDecodeCounters& c);

// The IMU's height above the road from one revolution's fitted ground plane [m]; nullopt
// when no plane was found. With the ENU origin at the start point on the road, this is the
// odometry frame's ENU height (GPS heights are too poor for it).
std::optional<double> ImuHeightAboveRoad(const LidarScan& scan,
                                         const Eigen::Isometry3d& T_imu_lidar,
                                         const FeatureExtractionConfig& config);

}  // namespace galio
