// The main thread's side of `galio live`: what the readers delivered, merged by time and fed to
// the run pipeline in the order `galio estimate` feeds a dataset: for each revolution the IMU
// up to (and one sample past) its last firing, every fix received so far, then the revolution.
//
// The run's clock is UTC minus t0, t0 the whole UTC second at or before the first revolution
// (so the first one is at t < 1 s, as in a dataset). IMU samples on the host clock are moved
// onto UTC with the host's offset at the time they are fed.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

#include "apps/live_inbox.h"
#include "apps/run_pipeline.h"

namespace galio {

class LiveFeeder {
 public:
  // `duration_s`: revolutions starting later than this after the first are not processed
  // (0: no limit). `max_backlog`: revolutions waiting beyond it are dropped, oldest first.
  LiveFeeder(RunPipeline* pipeline, double duration_s, size_t max_backlog);

  void Add(LiveBatch* batch);
  // Processes the first waiting revolution when its IMU is in; true when it did.
  bool Step(const std::optional<double>& host_to_utc);

  bool duration_reached() const { return duration_reached_; }
  std::optional<double> t0() const { return t0_; }  // [unix s]
  double last_t() const { return last_scan_t_; }    // [s] run clock, of the last revolution fed

  size_t queued_scans() const { return scans_.size(); }
  size_t queued_imu() const { return imu_.size(); }
  size_t queued_fixes() const { return fixes_.size(); }
  uint64_t processed() const { return processed_; }
  uint64_t dropped_scans() const { return dropped_scans_; }
  uint64_t dropped_imu() const { return dropped_imu_; }  // not after the one before, or stale

 private:
  struct Imu {
    ImuSample sample;
    bool host_clock = true;
  };
  // IMU waiting beyond this with no revolution to go with it is dropped [s].
  static constexpr double kImuHold_s = 30.0;

  RunPipeline* pipeline_;
  double duration_s_;
  size_t max_backlog_;
  std::deque<LidarScan> scans_;
  std::deque<Imu> imu_;
  std::deque<GnssFix> fixes_;
  std::optional<double> t0_;
  std::optional<double> first_scan_t_;
  double last_imu_t_ = -1e300;  // run clock
  double last_scan_t_ = 0;
  bool duration_reached_ = false;
  uint64_t processed_ = 0, dropped_scans_ = 0, dropped_imu_ = 0;
};

}  // namespace galio
