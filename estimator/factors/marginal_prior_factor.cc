#include "estimator/factors/marginal_prior_factor.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "estimator/factors/pose_manifold.h"
#include "estimator/geometry/so3.h"

namespace galio {

void LinearPrior::Transform(const Eigen::Isometry3d& T, const Eigen::Vector2d& tilt_change) {
  Eigen::Isometry3d pose = PoseFromArray(pose_lin);
  pose = T * pose;
  PoseToArray(pose, pose_lin);
  Eigen::Map<Eigen::Vector3d> v(speed_bias_lin);
  v = T.linear() * v;
  tilt_lin[0] += tilt_change.x();
  tilt_lin[1] += tilt_change.y();
  // dx_old = R^T dx_new for the world-frame blocks, so J_new = J_old R^T there.
  J.middleCols<3>(0) = J.middleCols<3>(0) * T.linear().transpose();
  J.middleCols<3>(6) = J.middleCols<3>(6) * T.linear().transpose();
}

void LinearPrior::AddTiltNoise(double q) {
  if (!(q > 0)) return;
  // The prior's minimum (least squares, J may be rank-deficient) stays the minimum.
  const VectorPd dx_min = J.completeOrthogonalDecomposition().solve(-r0);
  const MatrixPd L = J.transpose() * J;
  const Eigen::Matrix<double, kPriorSize, 2> LE = L.rightCols<2>();
  const Eigen::Matrix2d M = Eigen::Matrix2d::Identity() / q + LE.bottomRows<2>();
  MatrixPd L_new = L - LE * M.ldlt().solve(LE.transpose());
  L_new = 0.5 * (L_new + L_new.transpose());
  const Eigen::SelfAdjointEigenSolver<MatrixPd> eig(L_new);
  const VectorPd d = eig.eigenvalues().cwiseMax(0.0);
  J = d.cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
  r0 = -J * dx_min;
}

bool MarginalPriorFactor::Evaluate(double const* const* parameters, double* residuals,
                                   double** jacobians) const {
  const double* pose = parameters[0];
  const double* speed_bias = parameters[1];
  const double* tilt = parameters[2];
  VectorPd dx;
  dx.head<3>() = PoseTranslation(pose) - PoseTranslation(prior_.pose_lin);
  const Eigen::Quaterniond dq = PoseRotation(prior_.pose_lin).conjugate() * PoseRotation(pose);
  const Eigen::Vector3d dtheta = LogSO3(dq.normalized().toRotationMatrix());
  dx.segment<3>(3) = dtheta;
  dx.segment<9>(6) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(speed_bias) -
                     Eigen::Map<const Eigen::Matrix<double, 9, 1>>(prior_.speed_bias_lin);
  dx.tail<2>() << tilt[0] - prior_.tilt_lin[0], tilt[1] - prior_.tilt_lin[1];
  Eigen::Map<VectorPd> r(residuals);
  r = prior_.J * dx + prior_.r0;
  if (jacobians) {
    if (jacobians[0]) {
      Eigen::Matrix<double, kPriorSize, 6> J_pose = prior_.J.leftCols<6>();
      J_pose.middleCols<3>(3) = prior_.J.middleCols<3>(3) * RightJacobianInvSO3(dtheta);
      Eigen::Map<Eigen::Matrix<double, kPriorSize, 7, Eigen::RowMajor>> out(jacobians[0]);
      out = AmbientJacobian<kPriorSize>(J_pose, pose);
    }
    if (jacobians[1]) {
      Eigen::Map<Eigen::Matrix<double, kPriorSize, 9, Eigen::RowMajor>> out(jacobians[1]);
      out = prior_.J.middleCols<9>(6);
    }
    if (jacobians[2]) {
      Eigen::Map<Eigen::Matrix<double, kPriorSize, 2, Eigen::RowMajor>> out(jacobians[2]);
      out = prior_.J.rightCols<2>();
    }
  }
  return true;
}

}  // namespace galio
