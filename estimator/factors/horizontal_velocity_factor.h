// A measured horizontal velocity of the IMU in the odometry frame: the GNSS receiver's Doppler
// velocity over ground, turned into the odometry frame with the pose graph's current
// alignment (RunPipeline feeds it, Estimator::AddVelocity takes it).
//
// It is what the LiDAR cannot give on a featureless road: the speed along it. Without it the
// window integrates the accelerometer there, and a tenth of a degree of tilt error is a
// velocity error growing by 2 cm/s every second, which on the open harbor grew into
// divergences; with it the along-road error stays at the Doppler's own few centimetres per
// second.
//
// Residual (2): r = (v_xy - v_measured) / sigma on the speed-bias block's velocity; linear, so
// the Jacobian is constant: d r / d v_xy = I / sigma, zero for v_z and the biases. The antenna's
// lever arm adds w x l to its velocity; for a roof antenna above the IMU that is the roll and
// pitch rates times a few decimetres, millimetres per second, and is left out.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

namespace galio {

class HorizontalVelocityFactor : public ceres::SizedCostFunction<2, 9> {
 public:
  HorizontalVelocityFactor(const Eigen::Vector2d& v_world_xy, double sigma_mps)
      : v_(v_world_xy), inv_sigma_(1.0 / sigma_mps) {}
  static ceres::CostFunction* Create(const Eigen::Vector2d& v_world_xy, double sigma_mps) {
    return new HorizontalVelocityFactor(v_world_xy, sigma_mps);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector2d> v(parameters[0]);
    Eigen::Map<Eigen::Vector2d> r(residuals);
    r = inv_sigma_ * (v - v_);
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 2, 9, Eigen::RowMajor>> J(jacobians[0]);
      J.setZero();
      J(0, 0) = J(1, 1) = inv_sigma_;
    }
    return true;
  }

 private:
  const Eigen::Vector2d v_;  // [m/s], odometry frame
  const double inv_sigma_;   // [1/(m/s)]
};

}  // namespace galio
