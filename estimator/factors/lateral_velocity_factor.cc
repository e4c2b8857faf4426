#include "estimator/factors/lateral_velocity_factor.h"

#include "estimator/factors/pose_manifold.h"
#include "estimator/geometry/so3.h"

namespace galio {

bool LateralVelocityFactor::Evaluate(double const* const* parameters, double* residuals,
                                     double** jacobians) const {
  const double* pose = parameters[0];
  const Eigen::Matrix3d R = PoseRotation(pose).normalized().toRotationMatrix();
  const Eigen::Map<const Eigen::Vector3d> v(parameters[1]);
  const Eigen::Map<const Eigen::Vector3d> bg(parameters[1] + 3);
  const Eigen::Vector3d v_body = R.transpose() * v;
  const Eigen::Vector3d v_axle = v_body + (gyro_ - bg).cross(axle_);
  residuals[0] = inv_sigma_ * v_axle.y();
  if (jacobians) {
    if (jacobians[0]) {
      Eigen::Matrix<double, 1, 6> J = Eigen::Matrix<double, 1, 6>::Zero();
      J.rightCols<3>() = inv_sigma_ * Hat(v_body).row(1);
      Eigen::Map<Eigen::Matrix<double, 1, 7>> out(jacobians[0]);
      out = AmbientJacobian<1>(J, pose);
    }
    if (jacobians[1]) {
      Eigen::Map<Eigen::Matrix<double, 1, 9>> out(jacobians[1]);
      out.setZero();
      out.leftCols<3>() = inv_sigma_ * R.transpose().row(1);
      out.middleCols<3>(3) = inv_sigma_ * Hat(axle_).row(1);
    }
  }
  return true;
}

}  // namespace galio
