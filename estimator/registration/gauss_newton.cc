#include "estimator/registration/gauss_newton.h"

#include <Eigen/Cholesky>

#include "estimator/geometry/so3.h"

namespace galio {
namespace {

// PoseManifold's Plus on an isometry: t + dp, R Exp(dtheta).
Eigen::Isometry3d Plus(const Eigen::Isometry3d& T, const Eigen::Matrix<double, 6, 1>& delta) {
  Eigen::Isometry3d out = T;
  out.translation() += delta.head<3>();
  out.linear() = T.linear() * ExpSO3(delta.tail<3>());
  return out;
}

}  // namespace

GaussNewtonSummary SolveGaussNewton(const Correspondences& matches, const RobustLossConfig& loss,
                                    int max_iterations, double step_translation_m,
                                    double step_rotation_rad, Eigen::Isometry3d* T_world_imu) {
  GaussNewtonSummary summary;
  const PreparedFeatures problem(matches, loss);
  FeatureLinearization lin = problem.Linearize(*T_world_imu);
  summary.initial_cost = summary.final_cost = lin.cost;
  for (int it = 0; it < max_iterations; ++it) {
    // A whisper of damping keeps the solve defined in a direction nothing constrains (a
    // featureless corridor), without biasing the constrained ones.
    Matrix6d H = lin.information;
    H.diagonal().array() += 1e-9 * H.diagonal().maxCoeff() + 1e-12;
    const Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(lin.gradient);
    double scale = 1.0;
    bool improved = false;
    for (int halving = 0; halving < 5; ++halving, scale *= 0.5) {
      const Eigen::Isometry3d candidate = Plus(*T_world_imu, scale * delta);
      FeatureLinearization next = problem.Linearize(candidate);
      if (next.cost <= lin.cost) {
        *T_world_imu = candidate;
        lin = std::move(next);
        improved = true;
        break;
      }
    }
    summary.iterations = it + 1;
    summary.final_cost = lin.cost;
    const Eigen::Matrix<double, 6, 1> step = scale * delta;
    if (!improved ||
        (step.head<3>().norm() < step_translation_m && step.tail<3>().norm() < step_rotation_rad)) {
      summary.converged = true;
      break;
    }
  }
  return summary;
}

}  // namespace galio
