// The drive's pose record while it grows, shared between the thread that drives and the
// threads that simulate the LiDAR behind it. The ground truth is a uniform cubic B-spline over
// these poses, and such a spline is local (a segment depends on 4 control poses), so each
// revolution is simulated on a spline of its own, fitted to the control poses around it with
// the same arithmetic: it can start as soon as the drive has passed it, and its result does not
// depend on when that was.
#pragma once

#include <condition_variable>
#include <mutex>
#include <vector>

#include "common/stamped_pose.h"
#include "estimator/spline/se3_spline.h"

namespace galio {

class TruthFeed {
 public:
  // Poses come every knot_spacing_s [s]; revolution k spans [first_start_s + k period_s,
  // first_start_s + (k + 1) period_s].
  TruthFeed(double knot_spacing_s, double first_start_s, double period_s);
  TruthFeed(const TruthFeed&) = delete;
  TruthFeed& operator=(const TruthFeed&) = delete;

  // Drive side: poses in time order, then Close() once no more will come. Close(false) says
  // the drive failed: every WaitFor returns false from then on.
  void Append(const StampedPose& pose);
  void Close(bool complete = true);

  double RevolutionStart(int k) const { return first_start_s_ + k * period_s_; }

  // LiDAR side, from any thread: blocks until the poses around revolution k are all there
  // (true), or the feed is closed without revolution k (false). Revolution k exists when the
  // truth spline over all poses reaches its end: k < floor((max_time - first_start) / period).
  bool WaitFor(int k);
  // Whether WaitFor(k) would return at once with true: the poses around revolution k are
  // there, or the feed is closed complete with revolution k in it. Never blocks.
  bool Ready(int k) const;
  // The spline for revolution k, once WaitFor(k) returned true: it contains the revolution with
  // at least a knot to spare at either end, and agrees with the full truth spline there up to
  // rounding (its time origin is a later knot).
  Se3Spline RevolutionTruth(int k) const;
  // Revolutions in the whole record; only after Close().
  int Revolutions() const;

 private:
  // Indices of the first and last control pose that RevolutionTruth(k) uses (the last one is
  // unclamped: it may lie beyond the poses recorded so far).
  int FirstControl(int k) const;
  int LastControl(int k) const;
  int RevolutionsOf(size_t pose_count) const;

  const double dt_, first_start_s_, period_s_;
  mutable std::mutex mutex_;
  std::condition_variable grown_;
  std::vector<StampedPose> poses_;
  bool closed_ = false;
  bool failed_ = false;
};

}  // namespace galio
