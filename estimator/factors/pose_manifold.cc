#include "estimator/factors/pose_manifold.h"

#include "estimator/geometry/so3.h"

namespace galio {

void PoseToArray(const Eigen::Isometry3d& T, double* x) {
  Eigen::Map<Eigen::Vector3d> p(x);
  p = T.translation();
  Eigen::Quaterniond q(T.rotation());
  q.normalize();
  Eigen::Map<Eigen::Quaterniond> q_out(x + 3);
  q_out = q;
}

Eigen::Isometry3d PoseFromArray(const double* x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = PoseRotation(x).normalized().toRotationMatrix();
  T.translation() = PoseTranslation(x);
  return T;
}

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  Eigen::Map<Eigen::Vector3d> p_out(x_plus_delta);
  p_out = PoseTranslation(x) + Eigen::Map<const Eigen::Vector3d>(delta);
  const Eigen::Quaterniond dq(ExpSO3(Eigen::Map<const Eigen::Vector3d>(delta + 3)));
  Eigen::Map<Eigen::Quaterniond> q_out(x_plus_delta + 3);
  q_out = (PoseRotation(x) * dq).normalized();
  return true;
}

Eigen::Matrix<double, 7, 6> PosePlusJacobian(const double* x) {
  // d(q * [dtheta/2, 1])/d(dtheta) at 0, in coefficient order (x, y, z, w).
  const Eigen::Quaterniond q = PoseRotation(x);
  Eigen::Matrix<double, 7, 6> J = Eigen::Matrix<double, 7, 6>::Zero();
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(3, 3) = 0.5 * (q.w() * Eigen::Matrix3d::Identity() + Hat(q.vec()));
  J.block<1, 3>(6, 3) = -0.5 * q.vec().transpose();
  return J;
}

bool PoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
  J = PosePlusJacobian(x);
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<Eigen::Vector3d> dp(y_minus_x);
  dp = PoseTranslation(y) - PoseTranslation(x);
  const Eigen::Quaterniond dq = PoseRotation(x).conjugate() * PoseRotation(y);
  Eigen::Map<Eigen::Vector3d> dtheta(y_minus_x + 3);
  dtheta = LogSO3(dq.normalized().toRotationMatrix());
  return true;
}

bool PoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  // At y = x the rotation part is 2 * Q^T, the pseudo-inverse of PlusJacobian's block.
  const Eigen::Matrix<double, 7, 6> P = PosePlusJacobian(x);
  Eigen::Matrix<double, 6, 7> M = Eigen::Matrix<double, 6, 7>::Zero();
  M.block<3, 3>(0, 0).setIdentity();
  M.block<3, 4>(3, 3) = 4.0 * P.block<4, 3>(3, 3).transpose();
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
  J = M;
  return true;
}

}  // namespace galio
