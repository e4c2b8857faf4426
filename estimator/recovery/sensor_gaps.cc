#include "estimator/recovery/sensor_gaps.h"

#include <cstdio>
#include <limits>
#include <utility>

namespace galio {
namespace {

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char text[200];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

}  // namespace

SensorGapMonitor::SensorGapMonitor(const SensorGapConfig& config, double imu_gap_s, bool use_imu)
    : config_(config), imu_gap_s_(imu_gap_s), use_imu_(use_imu) {}

void SensorGapMonitor::Imu(double t_prev, double t) {
  last_imu_t_ = t;
  const double dt = t - t_prev;
  if (!(dt > imu_gap_s_)) return;
  RunEvent e;
  e.t_s = t_prev;
  e.duration_s = dt;
  e.kind = "imu_gap";
  const std::string between = Format("no IMU sample between t = %.4f and %.4f s", t_prev, t);
  if (!use_imu_) {
    e.action = "ignored";
    e.detail = between + " (the IMU is not fused)";
  } else if (dt <= config_.imu_bridge_max_s) {
    e.action = "bridged";
    e.detail = between + "; preintegrated along interpolated readings with the gap noise";
  } else {
    e.action = "lidar_only";
    e.detail = between + Format("; longer than %.3f s: LiDAR-only", config_.imu_bridge_max_s);
    if (long_gap_) ready_.push_back(std::move(*long_gap_));  // two before one fused revolution
    long_gap_ = std::move(e);
    return;
  }
  ready_.push_back(std::move(e));
}

void SensorGapMonitor::Revolution(double t_start, double t_end, const char* action) {
  if (last_scan_end_ && t_start - *last_scan_end_ > config_.lidar_gap_s) {
    RunEvent e;
    e.t_s = *last_scan_end_;
    e.duration_s = t_start - *last_scan_end_;
    e.kind = "lidar_gap";
    e.action = action;
    e.detail = Format("no revolution between t = %.3f and %.3f s", *last_scan_end_, t_start);
    ready_.push_back(std::move(e));
  }
  last_scan_end_ = t_end;
}

void SensorGapMonitor::ImuFused(double t, bool restarted) {
  if (!long_gap_ && !restarted) return;
  if (!long_gap_) {  // a long gap before the estimator was fusing: nothing to report
    lidar_only_revolutions_ = 0;
    return;
  }
  long_gap_->detail +=
      Format(" for %.0f revolutions (constant-velocity prediction); ", lidar_only_revolutions_) +
      (restarted ? Format("IMU fusion restarted at t = %.3f s", t)
                 : Format("IMU fused again from t = %.3f s", t));
  ready_.push_back(std::move(*long_gap_));
  long_gap_.reset();
  lidar_only_revolutions_ = 0;
}

void SensorGapMonitor::InBootstrap(double t_prev, double t, bool restarted) {
  auto overlaps = [&](const RunEvent& e) {
    return e.kind == "imu_gap" && e.t_s < t && e.t_s + e.duration_s > t_prev;
  };
  for (auto it = ready_.begin(); it != ready_.end();) {
    if (overlaps(*it)) {
      bootstrap_gaps_.push_back({std::move(*it)});
      it = ready_.erase(it);
    } else {
      ++it;
    }
  }
  if (long_gap_ && overlaps(*long_gap_)) {
    bootstrap_gaps_.push_back({std::move(*long_gap_)});
    long_gap_.reset();
  }
  // A gap over several revolutions may restart the window at a later one than it began in.
  for (BootstrapGap& g : bootstrap_gaps_) g.restarted |= restarted && overlaps(g.event);
  ReleaseBootstrapGaps(t);
}

void SensorGapMonitor::BootstrapEnded(double t) {
  ReleaseBootstrapGaps(t);
  for (BootstrapGap& g : bootstrap_gaps_) {  // still open: as Imu() made it
    if (g.event.action == "lidar_only") {
      if (long_gap_) ready_.push_back(std::move(*long_gap_));
      long_gap_ = std::move(g.event);
    } else {
      ready_.push_back(std::move(g.event));
    }
  }
  bootstrap_gaps_.clear();
}

void SensorGapMonitor::ReleaseBootstrapGaps(double t) {
  for (auto it = bootstrap_gaps_.begin(); it != bootstrap_gaps_.end();) {
    RunEvent& e = it->event;
    if (e.t_s + e.duration_s > t) {
      ++it;
      continue;
    }
    e.action = it->restarted ? "bootstrap_restarted" : "lidar_only";
    e.detail = Format("no IMU sample between t = %.4f and %.4f s", e.t_s, e.t_s + e.duration_s) +
               (it->restarted ? "; inside the moving start's LiDAR-only bootstrap: its gravity "
                                "estimate starts again after the gap, not across it"
                              : "; inside the moving start's LiDAR-only bootstrap, outside "
                                "its gravity window: nothing to bridge");
    ready_.push_back(std::move(e));
    it = bootstrap_gaps_.erase(it);
  }
}

std::vector<RunEvent> SensorGapMonitor::Take(bool final) {
  if (final) ReleaseBootstrapGaps(std::numeric_limits<double>::infinity());
  if (final && !long_gap_ && lidar_only_revolutions_ > 0 && last_imu_t_ && last_scan_end_ &&
      *last_scan_end_ > *last_imu_t_) {  // the IMU stopped for good
    RunEvent e;
    e.t_s = *last_imu_t_;
    e.duration_s = *last_scan_end_ - *last_imu_t_;
    e.kind = "imu_gap";
    e.action = "lidar_only";
    e.detail = Format("no IMU sample after t = %.4f s: LiDAR-only", *last_imu_t_);
    long_gap_ = std::move(e);
  }
  if (final && long_gap_) {
    long_gap_->detail += Format(" for %.0f revolutions; the run ended before the IMU was fused",
                                lidar_only_revolutions_);
    ready_.push_back(std::move(*long_gap_));
    long_gap_.reset();
    lidar_only_revolutions_ = 0;
  }
  std::vector<RunEvent> out = std::move(ready_);
  ready_.clear();
  return out;
}

}  // namespace galio
