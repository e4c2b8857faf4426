#include "estimator/factors/pose_prior_factor.h"

#include <Eigen/Eigenvalues>

#include "estimator/factors/pose_manifold.h"
#include "estimator/geometry/so3.h"

namespace galio {

bool PosePriorFactor::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  const double* x = parameters[0];
  const Eigen::Vector3d p = PoseTranslation(x);
  const Eigen::Matrix3d R = PoseRotation(x).normalized().toRotationMatrix();
  const Eigen::Vector3d phi = LogSO3(R_measured_.transpose() * R);
  Eigen::Matrix<double, 6, 1> e;
  e << p - p_measured_, phi;
  Eigen::Map<Eigen::Matrix<double, 6, 1>> r(residuals);
  r = sqrt_info_ * e;
  if (jacobians && jacobians[0]) {
    Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
    J.block<3, 3>(0, 0).setIdentity();
    J.block<3, 3>(3, 3) = RightJacobianInvSO3(phi);
    Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> out(jacobians[0]);
    out = AmbientJacobian<6>(sqrt_info_ * J, x);
  }
  return true;
}

Eigen::Matrix<double, 6, 6> SqrtInformation(const Eigen::Matrix<double, 6, 6>& information) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(
      0.5 * (information + information.transpose()));
  const Eigen::Matrix<double, 6, 1> sqrt_values = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return sqrt_values.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace galio
