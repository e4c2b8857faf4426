// A GPS fix as a unary constraint on an IMU pose: the antenna sits at lever arm l in the IMU
// (body) frame, so the pose predicts the antenna at p + R l in the world (ENU) frame.
//
// Residual (3): r = S (p + R l - z), S^T S = information of the fix [1/m^2].
// Jacobian in the PoseManifold tangent [dp (world), dtheta (body)]: R Exp(dtheta) l ~
// R l - R [l]x dtheta, so dr/d(dp) = S and dr/d(dtheta) = -S R [l]x.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

namespace galio {

class GpsPositionFactor : public ceres::SizedCostFunction<3, 7> {
 public:
  GpsPositionFactor(const Eigen::Vector3d& z_world, const Eigen::Vector3d& lever_arm_body,
                    const Eigen::Matrix3d& sqrt_info)
      : z_world_(z_world), lever_arm_body_(lever_arm_body), sqrt_info_(sqrt_info) {}

  static ceres::CostFunction* Create(const Eigen::Vector3d& z_world,
                                     const Eigen::Vector3d& lever_arm_body,
                                     const Eigen::Matrix3d& sqrt_info) {
    return new GpsPositionFactor(z_world, lever_arm_body, sqrt_info);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const Eigen::Vector3d z_world_;
  const Eigen::Vector3d lever_arm_body_;
  const Eigen::Matrix3d sqrt_info_;
};

}  // namespace galio
