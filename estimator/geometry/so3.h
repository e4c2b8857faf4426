// Rotation and rigid-motion helpers on SO(3) and SE(3) with Eigen types.
// Conventions: a tangent vector of SE(3) is (rho, phi), translation part first;
// exp/log follow Barfoot, "State Estimation for Robotics", sections 7.1-7.2.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace galio {

using Vector6d = Eigen::Matrix<double, 6, 1>;

inline Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

inline Eigen::Vector3d Vee(const Eigen::Matrix3d& m) {
  return {0.5 * (m(2, 1) - m(1, 2)), 0.5 * (m(0, 2) - m(2, 0)), 0.5 * (m(1, 0) - m(0, 1))};
}

// Rodrigues' formula; series expansion near zero keeps it smooth.
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& phi);
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);
// Left Jacobian of SO(3) and its inverse.
Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& phi);
Eigen::Matrix3d LeftJacobianInvSO3(const Eigen::Vector3d& phi);
// Right Jacobian of SO(3): Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d).
Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& phi);
Eigen::Matrix3d RightJacobianInvSO3(const Eigen::Vector3d& phi);

// SE(3) exponential and logarithm as 4x4 homogeneous matrices.
Eigen::Matrix4d ExpSE3(const Vector6d& xi);
Vector6d LogSE3(const Eigen::Matrix4d& T);
// 4x4 matrix of the Lie algebra element xi = (rho, phi).
Eigen::Matrix4d HatSE3(const Vector6d& xi);

inline Eigen::Matrix4d ToMatrix(const Eigen::Isometry3d& T) { return T.matrix(); }
inline Eigen::Isometry3d ToIsometry(const Eigen::Matrix4d& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = m.block<3, 3>(0, 0);
  T.translation() = m.block<3, 1>(0, 3);
  return T;
}

}  // namespace galio
