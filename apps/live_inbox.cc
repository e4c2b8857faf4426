#include "apps/live_inbox.h"

#include <chrono>
#include <utility>

namespace galio {

const char* LiveSourceName(LiveSource s) {
  switch (s) {
    case LiveSource::kLidar:
      return "lidar";
    case LiveSource::kGnss:
      return "gnss";
    case LiveSource::kImu:
      return "imu";
  }
  return "?";
}

void LiveInbox::PushScan(LidarScan scan) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_.scans.push_back(std::move(scan));
    // Counted at once, so that a file reader does not run ahead before the next Take.
    ++backlog_[static_cast<int>(LiveSource::kLidar)];
  }
  changed_.notify_all();
}

void LiveInbox::PushImu(LiveImuBatch batch) {
  if (batch.samples.empty()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    backlog_[static_cast<int>(LiveSource::kImu)] += batch.samples.size();
    queued_.imu.push_back(std::move(batch));
  }
  changed_.notify_all();
}

void LiveInbox::PushFixes(std::vector<GnssFix> fixes) {
  if (fixes.empty()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_.fixes.insert(queued_.fixes.end(), fixes.begin(), fixes.end());
  }
  changed_.notify_all();
}

void LiveInbox::SetHostToUtc(double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  host_to_utc_ = seconds;
}

void LiveInbox::SetHealth(LiveSource source, const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  states_[static_cast<int>(source)].health = line;
}

void LiveInbox::End(LiveSource source, const std::string& why) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    LiveSourceState& s = states_[static_cast<int>(source)];
    s.ended = true;
    s.why = why;
  }
  changed_.notify_all();
}

bool LiveInbox::WaitForRoom(LiveSource source, size_t limit) {
  std::unique_lock<std::mutex> lock(mutex_);
  const int k = static_cast<int>(source);
  changed_.wait(lock, [&] { return stopping_ || backlog_[k] < limit; });
  return !stopping_;
}

void LiveInbox::SetBacklog(size_t revolutions, size_t imu_samples) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    size_t imu_queued = 0;
    for (const LiveImuBatch& b : queued_.imu) imu_queued += b.samples.size();
    backlog_[static_cast<int>(LiveSource::kLidar)] = revolutions + queued_.scans.size();
    backlog_[static_cast<int>(LiveSource::kImu)] = imu_samples + imu_queued;
  }
  changed_.notify_all();
}

void LiveInbox::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
}

bool LiveInbox::stopping() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stopping_;
}

void LiveInbox::Take(LiveBatch* out, double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (queued_.size() == 0 && timeout_s > 0) {
    changed_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                      [&] { return queued_.size() > 0 || stopping_; });
  }
  *out = std::move(queued_);
  queued_ = LiveBatch();
}

std::optional<double> LiveInbox::host_to_utc() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return host_to_utc_;
}

LiveSourceState LiveInbox::state(LiveSource source) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return states_[static_cast<int>(source)];
}

}  // namespace galio
