#include "estimator/factors/imu_gravity_factor.h"

#include "estimator/geometry/so3.h"

namespace galio {

Eigen::Vector3d GravityFromTilt(const double* tilt, double gravity_mps2,
                                Eigen::Matrix<double, 3, 2>* dg_dtilt) {
  const Eigen::Vector3d a(tilt[0], tilt[1], 0.0);
  const Eigen::Vector3d g0(0.0, 0.0, -gravity_mps2);
  const Eigen::Matrix3d R = ExpSO3(a);
  if (dg_dtilt) *dg_dtilt = (-R * Hat(g0) * RightJacobianSO3(a)).leftCols<2>();
  return R * g0;
}

bool ImuGravityFactor::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  Eigen::Matrix<double, 3, 2> dg_dtilt;
  const Eigen::Vector3d g = GravityFromTilt(parameters[4], gravity_mps2_, &dg_dtilt);
  if (jacobians == nullptr || jacobians[4] == nullptr) {
    return imu_.EvaluateWithGravity(parameters, g, residuals, jacobians, nullptr);
  }
  Eigen::Matrix<double, 15, 3, Eigen::RowMajor> J_g;
  if (!imu_.EvaluateWithGravity(parameters, g, residuals, jacobians, J_g.data())) return false;
  Eigen::Map<Eigen::Matrix<double, 15, kTiltSize, Eigen::RowMajor>> J_tilt(jacobians[4]);
  J_tilt = J_g * dg_dtilt;
  return true;
}

}  // namespace galio
