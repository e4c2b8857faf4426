#include "sim/pose_recorder.h"

#include <algorithm>
#include <stdexcept>

namespace galio {
namespace {

Eigen::Isometry3d Interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double f) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = (1 - f) * a.translation() + f * b.translation();
  out.linear() = Eigen::Quaterniond(a.linear())
                     .slerp(f, Eigen::Quaterniond(b.linear()))
                     .normalized()
                     .toRotationMatrix();
  return out;
}

}  // namespace

PoseRecorder::PoseRecorder(double record_dt_s, double t0, const Eigen::Isometry3d& T0)
    : dt_(record_dt_s), t_first_(-2.0 * record_dt_s), t_prev_(t0), T_prev_(T0) {
  if (!(record_dt_s > 0)) throw std::runtime_error("record_dt_s must be > 0");
}

void PoseRecorder::Step(double t, const Eigen::Isometry3d& T, double t_stop,
                        const std::function<void(const StampedPose&)>& on_pose) {
  for (;;) {
    const double t_next = next_t();
    if (t_next > t + 1e-12 || t_next > t_stop + 1e-12) break;
    const double f = t > t_prev_ ? std::clamp((t_next - t_prev_) / (t - t_prev_), 0.0, 1.0) : 1.0;
    ++count_;
    on_pose({t_next, Interpolate(T_prev_, T, f)});
  }
  t_prev_ = t;
  T_prev_ = T;
}

}  // namespace galio
