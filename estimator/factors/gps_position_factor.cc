#include "estimator/factors/gps_position_factor.h"

#include "estimator/factors/pose_manifold.h"
#include "estimator/geometry/so3.h"

namespace galio {

bool GpsPositionFactor::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
  const double* x = parameters[0];
  const Eigen::Matrix3d R = PoseRotation(x).normalized().toRotationMatrix();
  Eigen::Map<Eigen::Vector3d> r(residuals);
  r = sqrt_info_ * (PoseTranslation(x) + R * lever_arm_body_ - z_world_);
  if (jacobians && jacobians[0]) {
    Eigen::Matrix<double, 3, 6> J;
    J << sqrt_info_, -sqrt_info_ * R * Hat(lever_arm_body_);
    Eigen::Map<Eigen::Matrix<double, 3, 7, Eigen::RowMajor>> out(jacobians[0]);
    out = AmbientJacobian<3>(J, x);
  }
  return true;
}

}  // namespace galio
