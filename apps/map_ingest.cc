#include "apps/map_ingest.h"

#include <utility>

namespace galio {

MapIngest::MapIngest(const MapBuilderConfig& config, const Eigen::Isometry3d& T_imu_lidar)
    : builder_(config),
      deskewer_(T_imu_lidar),
      sensor_origin_body_(T_imu_lidar.translation()),
      thinning_(config.scan_voxel_size_m),
      thread_([this] { Loop(); }) {}

MapIngest::~MapIngest() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void MapIngest::RethrowFailure() {
  if (failure_) std::rethrow_exception(failure_);
}

void MapIngest::Add(double t, const LidarScan& scan, const ScanMotion& motion) {
  Job job{t, scan, motion};
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return queue_.size() < kMaxQueued || failure_; });
  RethrowFailure();
  queue_.push_back(std::move(job));
  lock.unlock();
  changed_.notify_all();
}

const MapBuilder& MapIngest::Finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return (queue_.empty() && !busy_) || failure_; });
  RethrowFailure();
  return builder_;
}

void MapIngest::Loop() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
    }
    std::exception_ptr failure;
    try {
      Process(&job);
    } catch (...) {
      failure = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      busy_ = false;
      if (failure && !failure_) failure_ = failure;
    }
    changed_.notify_all();
  }
}

void MapIngest::Process(Job* job) {
  // Thin the revolution to the builder's resolution before de-skewing: the builder keeps one
  // point per scan voxel anyway, and de-skewing is the costly part.
  const LidarScan& scan = job->scan;
  positions_.clear();
  for (const LidarPoint& p : scan.points) positions_.emplace_back(p.x, p.y, p.z);
  thinning_.Downsample(positions_, &chosen_);
  thinned_.t_start = scan.t_start;
  thinned_.t_end = scan.t_end;
  thinned_.points.clear();
  for (int32_t k : chosen_) thinned_.points.push_back(scan.points[k]);
  deskewer_.Apply(job->motion, scan.t_end, &thinned_);
  builder_.AddScan(job->t, thinned_, sensor_origin_body_);
}

}  // namespace galio
