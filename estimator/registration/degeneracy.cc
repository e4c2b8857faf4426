#include "estimator/registration/degeneracy.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "common/config_check.h"
#include "common/units.h"
#include "estimator/factors/pose_manifold.h"

namespace galio {
namespace {

// Pseudo-inverse of a symmetric positive semi-definite 3x3: an unconstrained direction of the
// other block carries no coupling (H PSD implies H_tr v = 0 when v^T H_rr v = 0).
Eigen::Matrix3d PseudoInverse(const Eigen::Matrix3d& A) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  const double tol = 1e-12 * std::max(eig.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
  Eigen::Vector3d inv = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (eig.eigenvalues()[i] > tol) inv[i] = 1.0 / eig.eigenvalues()[i];
  }
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

// Eigen-decomposes one Schur complement and appends its degenerate directions.
void AnalyzeBlock(const Eigen::Matrix3d& info, double min_eigenvalue, double min_ratio,
                  Eigen::Vector3d* eigenvalues, Eigen::Matrix3d* eigenvectors,
                  std::vector<Eigen::Vector3d>* degenerate) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (info + info.transpose()));
  *eigenvalues = eig.eigenvalues();
  *eigenvectors = eig.eigenvectors();
  const double largest = std::max((*eigenvalues)[2], 0.0);
  for (int i = 0; i < 3; ++i) {
    const double lambda = (*eigenvalues)[i];
    if (lambda < min_eigenvalue || lambda < min_ratio * largest) {
      degenerate->push_back(eigenvectors->col(i));
    }
  }
}

}  // namespace

DegeneracyReport AnalyzeDegeneracy(const Eigen::Matrix<double, 6, 6>& information,
                                   const DegeneracyConfig& config) {
  CheckConfigRanges(config, "DegeneracyConfig");
  const Eigen::Matrix3d H_tt = information.topLeftCorner<3, 3>();
  const Eigen::Matrix3d H_tr = information.topRightCorner<3, 3>();
  const Eigen::Matrix3d H_rr = information.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d translation = H_tt - H_tr * PseudoInverse(H_rr) * H_tr.transpose();
  const Eigen::Matrix3d rotation = H_rr - H_tr.transpose() * PseudoInverse(H_tt) * H_tr;

  DegeneracyReport report;
  const double sigma_t = config.max_translation_sigma_m;
  const double sigma_r = DegToRad(config.max_rotation_sigma_deg);
  AnalyzeBlock(translation, 1.0 / (sigma_t * sigma_t), config.min_eigenvalue_ratio,
               &report.translation_eigenvalues, &report.translation_eigenvectors,
               &report.degenerate_translation);
  AnalyzeBlock(rotation, 1.0 / (sigma_r * sigma_r), config.min_eigenvalue_ratio,
               &report.rotation_eigenvalues, &report.rotation_eigenvectors,
               &report.degenerate_rotation);
  report.degenerate = !report.degenerate_translation.empty() || !report.degenerate_rotation.empty();
  return report;
}

Eigen::Matrix<double, 6, 6> NonDegenerateProjection(const DegeneracyReport& report) {
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Identity();
  for (const Eigen::Vector3d& u : report.degenerate_translation) {
    Eigen::Matrix<double, 6, 1> e = Eigen::Matrix<double, 6, 1>::Zero();
    e.head<3>() = u.normalized();
    P -= e * e.transpose();
  }
  for (const Eigen::Vector3d& u : report.degenerate_rotation) {
    Eigen::Matrix<double, 6, 1> e = Eigen::Matrix<double, 6, 1>::Zero();
    e.tail<3>() = u.normalized();
    P -= e * e.transpose();
  }
  return P;
}

Eigen::Isometry3d NonDegenerateCorrection(const Eigen::Isometry3d& predicted,
                                          const Eigen::Isometry3d& registered,
                                          const DegeneracyReport& report) {
  if (!report.degenerate) return registered;
  // The step in the tangent the information (and so the report) is expressed in.
  double x[kPoseSize], y[kPoseSize], corrected[kPoseSize];
  Eigen::Matrix<double, 6, 1> delta;
  PoseToArray(predicted, x);
  PoseToArray(registered, y);
  const PoseManifold manifold;
  manifold.Minus(y, x, delta.data());
  delta = NonDegenerateProjection(report) * delta;
  manifold.Plus(x, delta.data(), corrected);
  return PoseFromArray(corrected);
}

}  // namespace galio
