#include "closed_loop/localization_output.h"

#include <algorithm>
#include <cmath>

namespace galio {

double YawOf(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.rotation();
  return std::atan2(R(1, 0), R(0, 0));
}

Eigen::Isometry3d Levelled(const Eigen::Isometry3d& T) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(YawOf(T), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.translation() = T.translation();
  return out;
}

LocalizationOutput::LocalizationOutput(const ImuNoiseConfig& imu) : propagator_(imu) {}

void LocalizationOutput::AddImu(const ImuSample& sample) { imu_.push_back(sample); }

void LocalizationOutput::Publish(double t_ready, const ScanEstimate& e,
                                 const Eigen::Isometry3d& T_out, const Eigen::Isometry3d& T_anchor,
                                 bool gps_aligned) {
  failed_in_row_ = e.status == EstimatorStatus::kRegistrationFailed ? failed_in_row_ + 1 : 0;
  Published p;
  p.t_ready = t_ready;
  p.state = e.state;
  p.state.t = e.t;
  p.T_route_odom = Levelled(T_anchor).inverse() * T_out * e.state.T_world_imu.inverse();
  p.status = e.status;
  p.gps_aligned = gps_aligned;
  p.failed_in_row = failed_in_row_;
  published_.push_back(p);
}

std::optional<LocalizationSample> LocalizationOutput::At(double tau) {
  // The newest revolution ready by tau replaces the one in use.
  while (published_.size() > 1 && published_[1].t_ready <= tau) {
    published_.pop_front();
    in_use_ = false;
  }
  if (published_.empty() || published_.front().t_ready > tau) return std::nullopt;
  const Published& p = published_.front();
  if (!in_use_) {
    propagated_ = p.state;
    in_use_ = true;
  }
  // Samples are kept from the last one at or before the oldest state still to propagate: the
  // one in use, or a revolution published later (its time lies after the newest published).
  const double t_keep = std::min(propagated_.t, published_.back().state.t);
  while (imu_.size() > 1 && imu_[1].t <= t_keep) imu_.pop_front();
  // The samples from the last at or before the propagated state to the newest at or before tau.
  std::vector<ImuSample> span;
  for (const ImuSample& s : imu_) {
    if (s.t > tau) break;
    if (s.t <= propagated_.t) span.clear();
    span.push_back(s);
  }
  if (span.size() >= 2 && span.front().t <= propagated_.t && span.back().t > propagated_.t) {
    propagated_ = propagator_.Propagate(propagated_, span, span.back().t);
  }
  LocalizationSample out;
  out.t = propagated_.t;
  out.T_route_imu = p.T_route_odom * propagated_.T_world_imu;
  out.age_s = propagated_.t - p.state.t;
  out.status = p.status;
  out.gps_aligned = p.gps_aligned;
  out.failed_in_row = p.failed_in_row;
  return out;
}

}  // namespace galio
