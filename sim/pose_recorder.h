// The drive's pose record: the body pose every record_dt_s, interpolated between the physics
// steps (MuJoCo's step is finer and not a divisor of the record spacing in general). The
// record starts at t_first (two spacings before t = 0, so that a spline with knots at the
// record is valid from t = 0 on) and is what the ground-truth spline is fitted to.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <functional>

#include "common/stamped_pose.h"

namespace galio {

// Knot spacing of the ground-truth spline [s], the record's spacing: fine enough that the
// spline follows the chassis (error ~ a dt^2 / 6, micrometres), coarse enough to smooth
// contact chatter.
inline constexpr double kTruthKnotSpacing = 0.005;

class PoseRecorder {
 public:
  // (t0, T0): the state the first step starts from.
  PoseRecorder(double record_dt_s, double t0, const Eigen::Isometry3d& T0);

  // After a physics step to (t, T): every record time in (previous step, t] and at or before
  // t_stop goes to on_pose, in order.
  void Step(double t, const Eigen::Isometry3d& T, double t_stop,
            const std::function<void(const StampedPose&)>& on_pose);

  size_t count() const { return count_; }
  double record_dt_s() const { return dt_; }
  double t_first() const { return t_first_; }
  // The time of the next pose to be recorded.
  double next_t() const { return t_first_ + static_cast<double>(count_) * dt_; }

 private:
  double dt_, t_first_;
  double t_prev_;
  Eigen::Isometry3d T_prev_;
  size_t count_ = 0;
};

}  // namespace galio
