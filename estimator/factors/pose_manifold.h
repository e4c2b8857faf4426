// The pose parameter block used by every Ceres problem in galio, and its manifold.
//
// A pose block is double[7] = [px, py, pz, qx, qy, qz, qw]: the translation and the unit
// quaternion (Eigen's coefficient order) of T_world_body. Its tangent is [dp, dtheta] with a
// world-frame translation step and a body-frame (right) rotation step:
//   Plus(x, d) = [p + dp, q * Exp(dtheta)].
// Residuals with analytic Jacobians derive them in the tangent (6 columns) and hand Ceres the
// ambient (7 columns) form AmbientJacobian(); Ceres multiplies it by PlusJacobian and recovers
// exactly the tangent Jacobian, because the rotation columns of PlusJacobian are orthogonal.
#pragma once

#include <ceres/manifold.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace galio {

constexpr int kPoseSize = 7;
constexpr int kPoseTangentSize = 6;

// Views of a pose block.
inline Eigen::Map<const Eigen::Vector3d> PoseTranslation(const double* x) {
  return Eigen::Map<const Eigen::Vector3d>(x);
}
inline Eigen::Map<const Eigen::Quaterniond> PoseRotation(const double* x) {
  return Eigen::Map<const Eigen::Quaterniond>(x + 3);
}
void PoseToArray(const Eigen::Isometry3d& T, double* x);
Eigen::Isometry3d PoseFromArray(const double* x);

class PoseManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPoseSize; }
  int TangentSize() const override { return kPoseTangentSize; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;  // 7x6 row-major
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;  // 6x7 row-major
};

// The 7x6 Jacobian of Plus at delta = 0.
Eigen::Matrix<double, 7, 6> PosePlusJacobian(const double* x);

// Converts a Jacobian with respect to the pose tangent [dp, dtheta] (R x 6) into the ambient
// form (R x 7) that Ceres expects from a cost function: J_ambient * PlusJacobian == J_tangent.
template <int R>
Eigen::Matrix<double, R, 7> AmbientJacobian(const Eigen::Matrix<double, R, 6>& J_tangent,
                                            const double* x) {
  // PlusJacobian = diag(I, 0.5 * Q) with Q^T Q = I (4x3), so its pseudo-inverse is
  // diag(I, 2 * Q^T).
  const Eigen::Matrix<double, 7, 6> P = PosePlusJacobian(x);
  Eigen::Matrix<double, 6, 7> P_pinv = Eigen::Matrix<double, 6, 7>::Zero();
  P_pinv.block<3, 3>(0, 0).setIdentity();
  P_pinv.block<3, 4>(3, 3) = 4.0 * P.block<4, 3>(3, 3).transpose();
  return J_tangent * P_pinv;
}

}  // namespace galio
