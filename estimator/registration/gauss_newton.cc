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

// Cost, gradient and Gauss-Newton information of the prior at T.
struct PriorTerm {
  double cost = 0;
  Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
  Matrix6d information = Matrix6d::Zero();
};

PriorTerm LinearizePrior(const PosePrior* prior, const Eigen::Isometry3d& T) {
  PriorTerm term;
  if (!prior) return term;
  const Eigen::Vector3d phi = LogSO3(prior->T_prior.rotation().transpose() * T.rotation());
  Eigen::Matrix<double, 6, 1> e;
  e << T.translation() - prior->T_prior.translation(), phi;
  Matrix6d J = Matrix6d::Identity();
  J.block<3, 3>(3, 3) = RightJacobianInvSO3(phi);
  term.cost = 0.5 * e.dot(prior->information * e);
  term.gradient = J.transpose() * prior->information * e;
  term.information = J.transpose() * prior->information * J;
  return term;
}

}  // namespace

GaussNewtonSummary SolveGaussNewton(const Correspondences& matches, const RobustLossConfig& loss,
                                    int max_iterations, double step_translation_m,
                                    double step_rotation_rad, Eigen::Isometry3d* T_world_imu,
                                    const PosePrior* prior) {
  GaussNewtonSummary summary;
  const PreparedFeatures problem(matches, loss);
  FeatureLinearization lin = problem.Linearize(*T_world_imu);
  PriorTerm pt = LinearizePrior(prior, *T_world_imu);
  summary.initial_cost = summary.final_cost = lin.cost + pt.cost;
  for (int it = 0; it < max_iterations; ++it) {
    // A whisper of damping keeps the solve defined in a direction nothing constrains (a
    // featureless corridor), without biasing the constrained ones.
    Matrix6d H = lin.information + pt.information;
    H.diagonal().array() += 1e-9 * H.diagonal().maxCoeff() + 1e-12;
    const Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(lin.gradient + pt.gradient);
    double scale = 1.0;
    bool improved = false;
    for (int halving = 0; halving < 5; ++halving, scale *= 0.5) {
      const Eigen::Isometry3d candidate = Plus(*T_world_imu, scale * delta);
      FeatureLinearization next = problem.Linearize(candidate);
      PriorTerm next_pt = LinearizePrior(prior, candidate);
      if (next.cost + next_pt.cost <= lin.cost + pt.cost) {
        *T_world_imu = candidate;
        lin = std::move(next);
        pt = next_pt;
        improved = true;
        break;
      }
    }
    summary.iterations = it + 1;
    summary.final_cost = lin.cost + pt.cost;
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
