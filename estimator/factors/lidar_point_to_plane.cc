#include "estimator/factors/lidar_point_to_plane.h"

#include <cmath>
#include <stdexcept>

#include "estimator/factors/pose_manifold.h"

namespace galio {
namespace {

Eigen::Vector3d Unit(const Eigen::Vector3d& n) {
  const double norm = n.norm();
  if (!(norm > 0) || !std::isfinite(norm)) {
    throw std::runtime_error("PointToPlaneResidual: plane normal is zero or not finite");
  }
  return n / norm;
}

}  // namespace

PointToPlaneResidual::PointToPlaneResidual(const Eigen::Vector3d& point_body,
                                           const Eigen::Vector3d& normal_world, double offset,
                                           double sqrt_information)
    : point_body(point_body),
      normal_world(Unit(normal_world)),
      offset(offset / normal_world.norm()),
      sqrt_information(sqrt_information) {}

bool LidarPointToPlaneFactor::Evaluate(double const* const* parameters, double* residuals,
                                       double** jacobians) const {
  const double* x = parameters[0];
  const Eigen::Matrix3d R = PoseRotation(x).normalized().toRotationMatrix();
  const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
  Eigen::Matrix<double, 1, 6> J_tangent;
  residuals[0] = ResidualAt(R, PoseTranslation(x), want_jacobian ? &J_tangent : nullptr);
  if (want_jacobian) {
    Eigen::Map<Eigen::Matrix<double, 1, 7>> J(jacobians[0]);
    J = AmbientJacobian<1>(J_tangent, x);
  }
  return true;
}

}  // namespace galio
