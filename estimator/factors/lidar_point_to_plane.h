// Point-to-plane residual of a body-frame LiDAR feature point against a world-frame plane.
//
// The point p is in the body (IMU) frame, already de-skewed and mapped from the LiDAR frame by
// the caller. The plane is {x : n . x + d = 0} with unit normal n in the world frame. For the
// pose block T_world_body = (R, t),
//   r = w (n . (R p + t) + d),
// the signed distance of the transformed point from the plane, times the square-root
// information w = 1 / sigma [1/m].
//
// Jacobian in the PoseManifold tangent [dp, dtheta] (dp world frame, dtheta body frame:
// t + dp, R Exp(dtheta)). With R Exp(dtheta) p ~= R p + R (dtheta x p) = R p - R [p]x dtheta:
//   dr/dp     = w n^T
//   dr/dtheta = -w n^T R [p]x = w (p x R^T n)^T        (since a^T [p]x b = a . (p x b))
// Evaluate() hands Ceres the ambient 1x7 form through AmbientJacobian().
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace galio {

// The residual's math, free of Ceres, shared by the cost function below and by solvers that
// linearise the same residual themselves (estimator/registration/gauss_newton.h).
struct PointToPlaneResidual {
  // normal_world need not be unit: it is normalised here (and offset with it). Throws
  // std::runtime_error for a zero or non-finite normal.
  PointToPlaneResidual(const Eigen::Vector3d& point_body, const Eigen::Vector3d& normal_world,
                       double offset, double sqrt_information);

  // The residual at pose (R, t) and, if J is not null, its Jacobian in the tangent [dp, dtheta].
  double Evaluate(const Eigen::Matrix3d& R_world_body, const Eigen::Vector3d& t_world_body,
                  Eigen::Matrix<double, 1, 6>* J) const {
    if (J != nullptr) {
      J->leftCols<3>() = sqrt_information * normal_world.transpose();
      J->rightCols<3>() =
          sqrt_information * point_body.cross(R_world_body.transpose() * normal_world).transpose();
    }
    return sqrt_information * (normal_world.dot(R_world_body * point_body + t_world_body) + offset);
  }

  Eigen::Vector3d point_body;    // [m]
  Eigen::Vector3d normal_world;  // unit
  double offset;                 // [m]
  double sqrt_information;       // [1/m]
};

class LidarPointToPlaneFactor : public ceres::SizedCostFunction<1, 7> {
 public:
  LidarPointToPlaneFactor(const Eigen::Vector3d& point_body, const Eigen::Vector3d& normal_world,
                          double offset, double sqrt_information)
      : residual_(point_body, normal_world, offset, sqrt_information) {}

  static ceres::CostFunction* Create(const Eigen::Vector3d& point_body,
                                     const Eigen::Vector3d& normal_world, double offset,
                                     double sqrt_information) {
    return new LidarPointToPlaneFactor(point_body, normal_world, offset, sqrt_information);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // The residual at pose (R, t) and, if J is not null, its Jacobian in the tangent [dp, dtheta].
  double ResidualAt(const Eigen::Matrix3d& R_world_body, const Eigen::Vector3d& t_world_body,
                    Eigen::Matrix<double, 1, 6>* J) const {
    return residual_.Evaluate(R_world_body, t_world_body, J);
  }

 private:
  const PointToPlaneResidual residual_;  // the measurement and its sqrt-information
};

}  // namespace galio
