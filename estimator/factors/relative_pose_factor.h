// Odometry between two poses: the measured relative motion T_ij = T_i^-1 T_j (from the
// LiDAR-inertial odometry), weighted by its information, for the GPS pose graph.
//
// Residual (6): r = S [R_i^T (p_j - p_i) - p_ij ; Log(R_ij^T R_i^T R_j)].
// Jacobians in the PoseManifold tangent [dp (world), dtheta (body)], with d = p_j - p_i and
// phi the rotation error:
//   translation: d/dp_i = -R_i^T, d/dtheta_i = [R_i^T d]x, d/dp_j = R_i^T, d/dtheta_j = 0;
//   rotation:    d/dtheta_i = -Jr^-1(phi) R_j^T R_i, d/dtheta_j = Jr^-1(phi),
// because (R_i Exp(a))^T = Exp(-a) R_i^T and Exp(-a) R = R Exp(-R^T a).
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace galio {

class RelativePoseFactor : public ceres::SizedCostFunction<6, 7, 7> {
 public:
  RelativePoseFactor(const Eigen::Isometry3d& T_i_j, const Eigen::Matrix<double, 6, 6>& sqrt_info)
      : p_ij_(T_i_j.translation()), R_ij_(T_i_j.rotation()), sqrt_info_(sqrt_info) {}

  static ceres::CostFunction* Create(const Eigen::Isometry3d& T_i_j,
                                     const Eigen::Matrix<double, 6, 6>& sqrt_info) {
    return new RelativePoseFactor(T_i_j, sqrt_info);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const Eigen::Vector3d p_ij_;
  const Eigen::Matrix3d R_ij_;
  const Eigen::Matrix<double, 6, 6> sqrt_info_;
};

}  // namespace galio
