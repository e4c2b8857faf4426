#include "sim/truth_feed.h"

#include <algorithm>
#include <cmath>

namespace galio {
namespace {

// Waiting LiDAR workers are woken every this many poses (and at the end), not at every one.
constexpr size_t kNotifyEvery = 16;

}  // namespace

TruthFeed::TruthFeed(double knot_spacing_s, double first_start_s, double period_s)
    : dt_(knot_spacing_s), first_start_s_(first_start_s), period_s_(period_s) {}

void TruthFeed::Append(const StampedPose& pose) {
  bool wake;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    poses_.push_back(pose);
    wake = poses_.size() % kNotifyEvery == 0;
  }
  if (wake) grown_.notify_all();
}

void TruthFeed::Close(bool complete) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    failed_ = !complete;
  }
  grown_.notify_all();
}

// Two knots of margin before the revolution and three after it keep every time of the
// revolution inside the local spline's valid range [t_first + dt, t_last - dt].
int TruthFeed::FirstControl(int k) const {
  const double s = (RevolutionStart(k) - poses_.front().t) / dt_;
  return std::max(0, static_cast<int>(std::floor(s)) - 2);
}

int TruthFeed::LastControl(int k) const {
  const double s = (RevolutionStart(k + 1) - poses_.front().t) / dt_;
  return static_cast<int>(std::ceil(s)) + 3;
}

int TruthFeed::RevolutionsOf(size_t pose_count) const {
  // The same expression as for the full spline: max_time = t0 + (controls - 2) dt.
  if (pose_count < 4) return 0;
  const double max_time = poses_.front().t + (static_cast<double>(pose_count) - 2.0) * dt_;
  return std::max(0, static_cast<int>(std::floor((max_time - first_start_s_) / period_s_)));
}

bool TruthFeed::WaitFor(int k) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto covered = [&] {
    return !poses_.empty() && LastControl(k) < static_cast<int>(poses_.size());
  };
  grown_.wait(lock, [&] { return closed_ || covered(); });
  if (failed_) return false;
  // A complete window implies that revolution k exists (its end lies 2 knots before the last
  // pose); after the end of the drive the count decides.
  return covered() || k < RevolutionsOf(poses_.size());
}

bool TruthFeed::Ready(int k) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (failed_ || poses_.empty()) return false;
  return LastControl(k) < static_cast<int>(poses_.size()) ||
         (closed_ && k < RevolutionsOf(poses_.size()));
}

Se3Spline TruthFeed::RevolutionTruth(int k) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const int first = FirstControl(k);
  const int last = std::min(LastControl(k), static_cast<int>(poses_.size()) - 1);
  Se3Spline spline(poses_[first].t, dt_);
  for (int i = first; i <= last; ++i) spline.Push(poses_[i].T_world_body);
  return spline;
}

int TruthFeed::Revolutions() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return RevolutionsOf(poses_.size());
}

}  // namespace galio
