#include "estimator/mapping/moving_point_filter.h"

#include <algorithm>
#include <cmath>

namespace galio {

MovingPointFilter::MovingPointFilter(const FreeSpaceConfig& config,
                                     const Eigen::Isometry3d& T_imu_lidar, int num_rings)
    : config_(config), T_imu_lidar_(T_imu_lidar), num_rings_(num_rings) {
  FreeSpaceImage check(config);  // validates the config once, here
}

int MovingPointFilter::RemoveInFreeSpace(const FreeSpaceImage& image,
                                         const Eigen::Isometry3d& T_world_imu,
                                         FeatureCloud* cloud) {
  int removed = 0;
  auto remove = [&](std::vector<Eigen::Vector3d>* points) {
    const auto end = std::remove_if(points->begin(), points->end(), [&](const Eigen::Vector3d& p) {
      return image.InFreeSpace(T_world_imu * p);
    });
    removed += static_cast<int>(points->end() - end);
    points->erase(end, points->end());
  };
  remove(&cloud->edges);
  remove(&cloud->surfaces);
  return removed;
}

int MovingPointFilter::Filter(const Eigen::Isometry3d& T_world_imu,
                              FeatureCloud* features_body) const {
  if (!config_.enabled || static_cast<int>(history_.size()) < config_.reference_age) return 0;
  return RemoveInFreeSpace(history_.front(), T_world_imu, features_body);
}

void MovingPointFilter::Hold(FeatureCloud features_body, const Eigen::Isometry3d& T_world_imu,
                             bool insert) {
  held_.push_back({std::move(features_body), T_world_imu, insert});
}

std::vector<MovingPointFilter::Held> MovingPointFilter::Release() {
  std::vector<Held> due;
  while (!held_.empty() &&
         (!config_.enabled || static_cast<int>(held_.size()) > config_.reference_age)) {
    due.push_back(std::move(held_.front()));
    held_.pop_front();
    Held& h = due.back();
    if (config_.enabled && h.insert && !history_.empty()) {
      RemoveInFreeSpace(history_.back(), h.T_world_imu, &h.features_body);
    }
  }
  return due;
}

void MovingPointFilter::Remember(const LidarScan& scan, const ScanWarp& warp,
                                 const Eigen::Isometry3d& T_world_imu) {
  if (!config_.enabled) return;
  // Every second return of each ring: a 0.4 deg bin still gets one, at half the cost.
  constexpr int kStride = 2;
  const Eigen::Isometry3f T_lidar_imu = T_imu_lidar_.inverse().cast<float>();
  points_lidar_.clear();
  rings_.clear();
  points_lidar_.reserve(scan.points.size() / kStride + 1);
  rings_.reserve(scan.points.size() / kStride + 1);
  taken_.assign(num_rings_, 0);
  for (const LidarPoint& p : scan.points) {
    if (p.ring >= num_rings_ || taken_[p.ring]++ % kStride != 0) continue;
    const Eigen::Vector3f xyz(p.x, p.y, p.z);
    if (!xyz.allFinite() || !std::isfinite(p.time)) continue;
    points_lidar_.push_back(T_lidar_imu * warp(xyz, scan.t_start + p.time).cast<float>());
    rings_.push_back(p.ring);
  }
  if (static_cast<int>(history_.size()) < config_.reference_age) {
    history_.emplace_back(config_);
  } else {
    // The oldest image's buffers serve the newest revolution (Build replaces all of it):
    // no allocation, and no config check, per revolution.
    history_.push_back(std::move(history_.front()));
    history_.pop_front();
  }
  history_.back().Build(points_lidar_, rings_, num_rings_, T_world_imu * T_imu_lidar_);
}

void MovingPointFilter::Transform(const Eigen::Isometry3d& T_new_old) {
  for (FreeSpaceImage& image : history_) image.Transform(T_new_old);
  for (Held& h : held_) h.T_world_imu = T_new_old * h.T_world_imu;
}

}  // namespace galio
