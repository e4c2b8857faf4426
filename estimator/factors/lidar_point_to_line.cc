#include "estimator/factors/lidar_point_to_line.h"

#include <cmath>
#include <stdexcept>

#include "estimator/factors/pose_manifold.h"

namespace galio {
namespace {

// Two unit vectors completing u / |u| to an orthonormal frame.
Eigen::Matrix<double, 3, 2> NormalBasis(const Eigen::Vector3d& direction) {
  const double norm = direction.norm();
  if (!(norm > 0) || !std::isfinite(norm)) {
    throw std::runtime_error("PointToLineResidual: line direction is zero or not finite");
  }
  const Eigen::Vector3d u = direction / norm;
  // Cross with the axis least aligned with u, so the product is well conditioned.
  Eigen::Index axis;
  u.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d b1 = u.cross(Eigen::Vector3d::Unit(axis)).normalized();
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = b1;
  B.col(1) = u.cross(b1);
  return B;
}

}  // namespace

PointToLineResidual::PointToLineResidual(const Eigen::Vector3d& point_body,
                                         const Eigen::Vector3d& line_point_world,
                                         const Eigen::Vector3d& direction_world,
                                         double sqrt_information)
    : point_body(point_body),
      line_point_world(line_point_world),
      basis_world(NormalBasis(direction_world)),
      sqrt_information(sqrt_information) {}

bool LidarPointToLineFactor::Evaluate(double const* const* parameters, double* residuals,
                                      double** jacobians) const {
  const double* x = parameters[0];
  const Eigen::Matrix3d R = PoseRotation(x).normalized().toRotationMatrix();
  const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
  Eigen::Matrix<double, 2, 6> J_tangent;
  Eigen::Map<Eigen::Vector2d> r(residuals);
  r = ResidualAt(R, PoseTranslation(x), want_jacobian ? &J_tangent : nullptr);
  if (want_jacobian) {
    Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> J(jacobians[0]);
    J = AmbientJacobian<2>(J_tangent, x);
  }
  return true;
}

}  // namespace galio
