#include "apps/live_feeder.h"

#include <cmath>

namespace galio {

LiveFeeder::LiveFeeder(RunPipeline* pipeline, double duration_s, size_t max_backlog)
    : pipeline_(pipeline), duration_s_(duration_s), max_backlog_(max_backlog) {}

void LiveFeeder::Add(LiveBatch* batch) {
  for (LidarScan& s : batch->scans) scans_.push_back(std::move(s));
  for (const LiveImuBatch& b : batch->imu) {
    for (const ImuSample& s : b.samples) imu_.push_back({s, b.host_clock});
  }
  fixes_.insert(fixes_.end(), batch->fixes.begin(), batch->fixes.end());
  *batch = LiveBatch();
  // The estimator fell behind the sensors: drop the oldest revolutions (the IMU between them
  // stays: the estimator predicts across the gap).
  while (scans_.size() > max_backlog_) {
    scans_.pop_front();
    ++dropped_scans_;
  }
  // No LiDAR to go with the IMU: keep only its last moments.
  while (scans_.empty() && imu_.size() > 1 &&
         imu_.back().sample.t - imu_.front().sample.t > kImuHold_s) {
    imu_.pop_front();
    ++dropped_imu_;
  }
}

bool LiveFeeder::Step(const std::optional<double>& host_to_utc) {
  if (scans_.empty() || duration_reached_) return false;
  LidarScan& scan = scans_.front();
  if (!t0_) t0_ = std::floor(scan.t_start);
  const double t_start = scan.t_start - *t0_, t_end = scan.t_end - *t0_;
  if (processed_ > 0 && t_end <= last_scan_t_) {  // not after the last one: the clock stepped
    scans_.pop_front();
    ++dropped_scans_;
    return true;
  }
  if (!first_scan_t_) first_scan_t_ = t_start;
  if (duration_s_ > 0 && t_start > *first_scan_t_ + duration_s_) {
    duration_reached_ = true;
    return false;
  }
  // The IMU up to (and one sample past) the revolution's last firing.
  while (last_imu_t_ < t_end) {
    if (imu_.empty()) return false;
    Imu& m = imu_.front();
    if (m.host_clock && !host_to_utc) return false;
    ImuSample s = m.sample;
    s.t += (m.host_clock ? *host_to_utc : 0.0) - *t0_;
    imu_.pop_front();
    if (s.t <= last_imu_t_) {
      ++dropped_imu_;
      continue;
    }
    pipeline_->AddImu(s);
    last_imu_t_ = s.t;
  }
  for (GnssFix f : fixes_) {
    if (f.utc == 0) continue;  // undated (the decoders drop those; a guard)
    f.t = f.utc - *t0_;
    pipeline_->AddFix(f);
  }
  fixes_.clear();
  LidarScan on_run_clock = std::move(scan);
  scans_.pop_front();
  on_run_clock.t_start = t_start;
  on_run_clock.t_end = t_end;
  pipeline_->AddScan(on_run_clock);
  last_scan_t_ = t_end;
  ++processed_;
  return true;
}

}  // namespace galio
