// The LiDAR stage of a simulation run: every revolution simulated and handed on in order, each
// on the truth around it from a TruthFeed, so it can run while the drive is still recording.
// With one thread the stage is a plain loop on the calling thread. With more, a pool of workers
// simulates whole revolutions, each into one buffer of a small ring, while the calling thread
// writes the finished ones in order; a revolution depends only on its index and the poses, so
// the output is the same for any thread count.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>

#include "common/sensor_data.h"
#include "sensor_models/ray_query.h"
#include "sensor_models/vlp16_model.h"
#include "sim/truth_feed.h"

namespace galio {

struct LidarStageResult {
  int revolutions = 0;
  int64_t points = 0;
};

// Revolution k of the feed (WaitFor(k) must have returned true), into *scan, ray-cast on
// `threads` threads (the scan does not depend on how many).
void ScanRevolution(const TruthFeed& feed, int k, const Vlp16Model& lidar,
                    const Eigen::Isometry3d& T_imu_lidar, const RayQuery& world, LidarScan* scan,
                    int threads = 1);

// Simulates revolutions 0, 1, ... until the feed has no more. `write(k, scan)` runs on the
// calling thread, in order; `written(k)` (may be empty) after it. With threads > 1 that many
// workers simulate besides the calling thread. An exception from a worker or from `write` stops
// the stage and is rethrown once every worker has ended.
LidarStageResult RunLidarStage(TruthFeed& feed, const Vlp16Model& lidar,
                               const Eigen::Isometry3d& T_imu_lidar, const RayQuery& world,
                               int threads, const std::function<void(int, const LidarScan&)>& write,
                               const std::function<void(int)>& written);

}  // namespace galio
