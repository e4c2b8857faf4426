// The IMU preintegration factor with the direction of gravity as an estimated parameter block.
//
// A static start levels the odometry frame with the accelerometer, so the frame is off by the
// accelerometer bias over g (0.2 m/s^2 tilts it by over 1 deg), and the map inherits that
// tilt. While the vehicle stands still tilt and bias cannot be told apart; once it has turned
// they separate (the bias turns with the body, gravity does not), but only if the estimator
// may move gravity: this block lets it, inside the sliding window and its marginal prior.
//
// The block is a tilt [ax, ay] [rad], a rotation vector without z part:
//   g_world = Exp([ax, ay, 0]) g0,  g0 = (0, 0, -|g|),
//   d g / d tilt = -Exp(a) [g0]x Jr(a), first two columns (Exp(a + d) ~ Exp(a) Exp(Jr(a) d)).
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "estimator/factors/imu_preintegration_factor.h"

namespace galio {

constexpr int kTiltSize = 2;

// g_world for a tilt block; with dg_dtilt, its Jacobian (3x2).
Eigen::Vector3d GravityFromTilt(const double* tilt, double gravity_mps2,
                                Eigen::Matrix<double, 3, 2>* dg_dtilt = nullptr);

class ImuGravityFactor : public ceres::SizedCostFunction<15, 7, 9, 7, 9, kTiltSize> {
 public:
  explicit ImuGravityFactor(const PreintegratedImu& preintegrated)
      : imu_(preintegrated), gravity_mps2_(preintegrated.noise().gravity_mps2) {}
  static ceres::CostFunction* Create(const PreintegratedImu& preintegrated) {
    return new ImuGravityFactor(preintegrated);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const ImuPreintegrationFactor imu_;
  const double gravity_mps2_;
};

}  // namespace galio
