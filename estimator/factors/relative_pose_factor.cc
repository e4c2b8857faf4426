#include "estimator/factors/relative_pose_factor.h"

#include "estimator/factors/pose_manifold.h"
#include "estimator/geometry/so3.h"

namespace galio {

bool RelativePoseFactor::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const double* xi = parameters[0];
  const double* xj = parameters[1];
  const Eigen::Matrix3d Ri = PoseRotation(xi).normalized().toRotationMatrix();
  const Eigen::Matrix3d Rj = PoseRotation(xj).normalized().toRotationMatrix();
  const Eigen::Vector3d d = PoseTranslation(xj) - PoseTranslation(xi);
  const Eigen::Vector3d phi = LogSO3(R_ij_.transpose() * Ri.transpose() * Rj);
  Eigen::Matrix<double, 6, 1> e;
  e << Ri.transpose() * d - p_ij_, phi;
  Eigen::Map<Eigen::Matrix<double, 6, 1>> r(residuals);
  r = sqrt_info_ * e;
  if (!jacobians) return true;
  const Eigen::Matrix3d Jr_inv = RightJacobianInvSO3(phi);
  if (jacobians[0]) {
    Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
    J.block<3, 3>(0, 0) = -Ri.transpose();
    J.block<3, 3>(0, 3) = Hat(Ri.transpose() * d);
    J.block<3, 3>(3, 3) = -Jr_inv * Rj.transpose() * Ri;
    Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> out(jacobians[0]);
    out = AmbientJacobian<6>(sqrt_info_ * J, xi);
  }
  if (jacobians[1]) {
    Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
    J.block<3, 3>(0, 0) = Ri.transpose();
    J.block<3, 3>(3, 3) = Jr_inv;
    Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> out(jacobians[1]);
    out = AmbientJacobian<6>(sqrt_info_ * J, xj);
  }
  return true;
}

}  // namespace galio
