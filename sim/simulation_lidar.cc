#include "sim/simulation_lidar.h"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace galio {
namespace {

// One buffer of the ring: which revolution it holds and whether that is finished.
struct Slot {
  LidarScan scan;
  int revolution = -1;
  bool ready = false;
};

constexpr int kNoEnd = 1 << 30;

// The ring and the hand-over between the workers and the writing thread.
class ScanRing {
 public:
  explicit ScanRing(int slots) : slots_(slots), ring_(slots) {}

  // Next revolution for a worker, once its buffer has been written; -1 when the end is known
  // to lie before it or the stage was stopped.
  int Claim() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return stop_ || next_ >= end_ || next_ < written_ + slots_; });
    if (stop_ || next_ >= end_) return -1;
    return next_++;
  }
  // Revolution k does not exist (nor any after it).
  void End(int revolution) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      end_ = std::min(end_, revolution);
    }
    changed_.notify_all();
  }
  LidarScan* Buffer(int revolution) { return &ring_[revolution % slots_].scan; }
  void Finished(int revolution) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      Slot& slot = ring_[revolution % slots_];
      slot.revolution = revolution;
      slot.ready = true;
    }
    changed_.notify_all();
  }
  // Waits for revolution k; nullptr when it does not exist or the stage was stopped.
  const LidarScan* WaitFor(int revolution) {
    std::unique_lock<std::mutex> lock(mutex_);
    Slot& slot = ring_[revolution % slots_];
    changed_.wait(lock, [&] {
      return stop_ || revolution >= end_ || (slot.ready && slot.revolution == revolution);
    });
    return stop_ || revolution >= end_ ? nullptr : &slot.scan;
  }
  void Written(int revolution) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ring_[revolution % slots_].ready = false;
      written_ = revolution + 1;
    }
    changed_.notify_all();
  }
  // Stops the stage; the first error is kept.
  void Stop(std::exception_ptr error) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
      if (!error_) error_ = error;
    }
    changed_.notify_all();
  }
  std::exception_ptr error() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return error_;
  }

 private:
  const int slots_;
  std::vector<Slot> ring_;
  std::mutex mutex_;
  std::condition_variable changed_;
  int next_ = 0;      // next revolution to hand out
  int written_ = 0;   // revolutions written so far
  int end_ = kNoEnd;  // first revolution known not to exist
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace

void ScanRevolution(const TruthFeed& feed, int k, const Vlp16Model& lidar,
                    const Eigen::Isometry3d& T_imu_lidar, const RayQuery& world, LidarScan* scan,
                    int threads) {
  const Se3Spline truth = feed.RevolutionTruth(k);
  const auto T_world_lidar = [&](double t) { return truth.Pose(t) * T_imu_lidar; };
  lidar.Scan(k, feed.RevolutionStart(k), T_world_lidar, world, threads, scan);
}

LidarStageResult RunLidarStage(TruthFeed& feed, const Vlp16Model& lidar,
                               const Eigen::Isometry3d& T_imu_lidar, const RayQuery& world,
                               int threads, const std::function<void(int, const LidarScan&)>& write,
                               const std::function<void(int)>& written) {
  LidarStageResult result;
  const auto handle = [&](int k, const LidarScan& scan) {
    write(k, scan);
    result.revolutions = k + 1;
    result.points += static_cast<int64_t>(scan.points.size());
    if (written) written(k);
  };
  if (threads <= 1) {
    LidarScan scan;
    for (int k = 0; feed.WaitFor(k); ++k) {
      ScanRevolution(feed, k, lidar, T_imu_lidar, world, &scan);
      handle(k, scan);
    }
    return result;
  }

  // Two buffers per worker: one being filled while the other waits to be written.
  ScanRing ring(2 * threads);
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (int w = 0; w < threads; ++w) {
    pool.emplace_back([&] {
      try {
        for (int k = ring.Claim(); k >= 0; k = ring.Claim()) {
          if (!feed.WaitFor(k)) {
            ring.End(k);
            break;
          }
          ScanRevolution(feed, k, lidar, T_imu_lidar, world, ring.Buffer(k));
          ring.Finished(k);
        }
      } catch (...) {
        ring.Stop(std::current_exception());
      }
    });
  }
  try {
    for (int k = 0;; ++k) {
      const LidarScan* scan = ring.WaitFor(k);
      if (scan == nullptr) break;
      handle(k, *scan);
      ring.Written(k);
    }
  } catch (...) {
    ring.Stop(std::current_exception());
  }
  ring.Stop(nullptr);  // releases workers waiting for a buffer
  for (std::thread& t : pool) t.join();
  if (std::exception_ptr error = ring.error()) std::rethrow_exception(error);
  return result;
}

}  // namespace galio
