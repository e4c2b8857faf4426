#include "estimator/window/window_fusion.h"

#include <utility>

namespace galio {

FusionResult WindowFusion::Fuse(const FusionInput& in, const std::vector<ImuSample>& imu,
                                SlidingWindow* window) const {
  FusionResult out;
  if (in.verdict.anchor) {
    // The biases and the tilt start from their estimates under the recovery's priors.
    SlidingWindow::RestartSigmas sigmas;
    sigmas.velocity_mps = recovery_.velocity_sigma_mps;
    sigmas.gyro_bias = recovery_.gyro_bias_sigma;
    sigmas.accel_bias = recovery_.accel_bias_sigma;
    sigmas.tilt_deg = recovery_.tilt_sigma_deg;
    window->Restart(sigmas);
    window->Add(*in.verdict.anchor, std::nullopt, in.T_world_imu_registered, in.information,
                in.gyro);
  } else {
    PreintegratedImu step =
        PreintegrateBetween(imu, in.state.t, in.t, imu_, in.state.gyro_bias, in.state.accel_bias);
    out.record.imu = step;
    window->Add(in.predicted, std::move(step),
                in.verdict.accepted ? std::optional<Eigen::Isometry3d>(in.T_world_imu_registered)
                                    : std::nullopt,
                in.information, in.gyro);
  }
  if (in.velocity_xy) window->ObserveNewestVelocity(*in.velocity_xy, in.velocity_sigma_mps);
  out.solved = window->Optimize();
  out.state = window->newest();
  if (in.verdict.accepted) {
    out.record.lidar_pose = in.T_world_imu_registered;
    out.record.lidar_sqrt_info = window->LidarSqrtInformation(in.information);
    out.record.weakest_sigma_m = in.weakest_sigma_m;
  }
  if (window->config().lateral_velocity_sigma_mps > 0) out.record.gyro = in.gyro;
  return out;
}

}  // namespace galio
