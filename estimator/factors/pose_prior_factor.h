// A unary constraint on a pose block: a measured pose with its information, such as the
// result of scan-to-map registration in the sliding window.
//
// Residual (6): r = S * [p - p_m ; Log(R_m^T R)], S^T S = information, in the PoseManifold
// tangent [dp (world), dtheta (body)]: the same coordinates as the registration's J^T J.
// Jacobian in the tangent: dr/d(dp) = S [I; 0], dr/d(dtheta) = S [0; Jr^-1(Log(R_m^T R))],
// since Log(R_m^T R Exp(d)) ~ Log(R_m^T R) + Jr^-1 d.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace galio {

class PosePriorFactor : public ceres::SizedCostFunction<6, 7> {
 public:
  PosePriorFactor(const Eigen::Isometry3d& T_measured, const Eigen::Matrix<double, 6, 6>& sqrt_info)
      : p_measured_(T_measured.translation()),
        R_measured_(T_measured.rotation()),
        sqrt_info_(sqrt_info) {}

  static ceres::CostFunction* Create(const Eigen::Isometry3d& T_measured,
                                     const Eigen::Matrix<double, 6, 6>& sqrt_info) {
    return new PosePriorFactor(T_measured, sqrt_info);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const Eigen::Vector3d p_measured_;
  const Eigen::Matrix3d R_measured_;
  const Eigen::Matrix<double, 6, 6> sqrt_info_;
};

// S with S^T S = information, for a symmetric positive semi-definite information matrix
// (eigen-decomposition, so degenerate directions simply get no weight).
Eigen::Matrix<double, 6, 6> SqrtInformation(const Eigen::Matrix<double, 6, 6>& information);

}  // namespace galio
