// Point-to-line residual of a body-frame LiDAR edge point against a world-frame line.
//
// The point p is in the body (IMU) frame, already de-skewed and mapped from the LiDAR frame by
// the caller. The line passes through a with unit direction u (world frame). B = [b1 b2] is an
// orthonormal basis of the plane normal to u, so for T_world_body = (R, t)
//   r = w B^T (R p + t - a)                                              (2-vector)
// is the offset of the transformed point from the line in that plane: |r| / w is the distance.
// Two components rather than LOAM's scalar distance keep the residual smooth at zero distance
// (the norm's gradient is undefined there). w = 1 / sigma [1/m] is the square-root information.
//
// Jacobian in the PoseManifold tangent [dp, dtheta] (t + dp, R Exp(dtheta)); with
// R Exp(dtheta) p ~= R p - R [p]x dtheta:
//   dr/dp     = w B^T
//   dr/dtheta = -w B^T R [p]x
// Evaluate() hands Ceres the ambient 2x7 form through AmbientJacobian().
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace galio {

// The residual's math, free of Ceres, shared by the cost function below and by solvers that
// linearise the same residual themselves (estimator/registration/gauss_newton.h).
struct PointToLineResidual {
  // direction_world need not be unit. Throws std::runtime_error for a zero or non-finite one.
  PointToLineResidual(const Eigen::Vector3d& point_body, const Eigen::Vector3d& line_point_world,
                      const Eigen::Vector3d& direction_world, double sqrt_information);

  // The residual at pose (R, t) and, if J is not null, its Jacobian in the tangent [dp, dtheta].
  Eigen::Vector2d Evaluate(const Eigen::Matrix3d& R_world_body, const Eigen::Vector3d& t_world_body,
                           Eigen::Matrix<double, 2, 6>* J) const {
    if (J != nullptr) {
      J->leftCols<3>() = sqrt_information * basis_world.transpose();
      // -B^T R [p]x row by row: -b^T R [p]x = (p x R^T b)^T.
      for (int i = 0; i < 2; ++i) {
        J->block<1, 3>(i, 3) =
            sqrt_information *
            point_body.cross(R_world_body.transpose() * basis_world.col(i)).transpose();
      }
    }
    return sqrt_information * basis_world.transpose() *
           (R_world_body * point_body + t_world_body - line_point_world);
  }

  Eigen::Vector3d point_body;               // [m]
  Eigen::Vector3d line_point_world;         // [m]
  Eigen::Matrix<double, 3, 2> basis_world;  // orthonormal, normal to the line
  double sqrt_information;                  // [1/m]
};

class LidarPointToLineFactor : public ceres::SizedCostFunction<2, 7> {
 public:
  LidarPointToLineFactor(const Eigen::Vector3d& point_body, const Eigen::Vector3d& line_point_world,
                         const Eigen::Vector3d& direction_world, double sqrt_information)
      : residual_(point_body, line_point_world, direction_world, sqrt_information) {}

  static ceres::CostFunction* Create(const Eigen::Vector3d& point_body,
                                     const Eigen::Vector3d& line_point_world,
                                     const Eigen::Vector3d& direction_world,
                                     double sqrt_information) {
    return new LidarPointToLineFactor(point_body, line_point_world, direction_world,
                                      sqrt_information);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // The residual at pose (R, t) and, if J is not null, its Jacobian in the tangent [dp, dtheta].
  Eigen::Vector2d ResidualAt(const Eigen::Matrix3d& R_world_body,
                             const Eigen::Vector3d& t_world_body,
                             Eigen::Matrix<double, 2, 6>* J) const {
    return residual_.Evaluate(R_world_body, t_world_body, J);
  }

 private:
  const PointToLineResidual residual_;  // the measurement and its sqrt-information
};

}  // namespace galio
