#include "estimator/factors/gps_displacement_factor.h"

#include "estimator/factors/pose_manifold.h"
#include "estimator/geometry/so3.h"

namespace galio {

bool GpsDisplacementFactor::Evaluate(double const* const* parameters, double* residuals,
                                     double** jacobians) const {
  const double* xa = parameters[0];
  const double* xb = parameters[1];
  const Eigen::Matrix3d Ra = PoseRotation(xa).normalized().toRotationMatrix();
  const Eigen::Matrix3d Rb = PoseRotation(xb).normalized().toRotationMatrix();
  const Eigen::Vector3d moved =
      (PoseTranslation(xb) + Rb * lever_b_) - (PoseTranslation(xa) + Ra * lever_a_);
  Eigen::Map<Eigen::Vector2d> r(residuals);
  r = sqrt_info_ * (moved.head<2>() - d_world_);
  if (!jacobians) return true;
  const Eigen::Matrix<double, 2, 3> SP = sqrt_info_ * Eigen::Matrix<double, 2, 3>::Identity();
  if (jacobians[0]) {
    Eigen::Matrix<double, 2, 6> J;
    J << -SP, SP * Ra * Hat(lever_a_);
    Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> out(jacobians[0]);
    out = AmbientJacobian<2>(J, xa);
  }
  if (jacobians[1]) {
    Eigen::Matrix<double, 2, 6> J;
    J << SP, -SP * Rb * Hat(lever_b_);
    Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> out(jacobians[1]);
    out = AmbientJacobian<2>(J, xb);
  }
  return true;
}

}  // namespace galio
