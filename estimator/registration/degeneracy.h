// Degeneracy of a pose estimate from its information matrix, after Zhang, Kaess and Singh,
// "On degeneracy of optimization-based state estimation problems" (ICRA 2016): directions in
// which the constraint's Hessian J^T J has small eigenvalues are those the measurements do not
// fix (a long corridor along its axis).
//
// Translation and rotation have different units, so each is judged on its own: the information
// on translation with rotation free is the Schur complement H_tt - H_tr H_rr^+ H_rt [1/m^2], and
// that on rotation H_rr - H_rt H_tt^+ H_tr [1/rad^2]. A direction is degenerate when the
// eigenvalue lambda along it is either small absolutely (the standard deviation 1/sqrt(lambda)
// exceeds max_*_sigma) or small against the block's largest eigenvalue (min_eigenvalue_ratio),
// the latter being independent of the noise level and the number of points assumed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace galio {

struct DegeneracyConfig {
  double max_translation_sigma_m = 0.1;  // 1/sqrt(lambda) above this is degenerate [m]
  double max_rotation_sigma_deg = 1.0;   // 1/sqrt(lambda) above this is degenerate [deg]
  double min_eigenvalue_ratio = 0.01;    // lambda / lambda_max of the block below this too

  template <class V>
  void VisitParams(V& v) {
    v.Double("max_translation_sigma_m", &max_translation_sigma_m, "m", 1e-6, 1e3,
             "translation standard deviation beyond which a direction is degenerate");
    v.Double("max_rotation_sigma_deg", &max_rotation_sigma_deg, "deg", 1e-6, 180,
             "rotation standard deviation beyond which a direction is degenerate");
    v.Double("min_eigenvalue_ratio", &min_eigenvalue_ratio, "", 0, 1,
             "eigenvalue relative to the block's largest below which a direction is degenerate");
  }
};

struct DegeneracyReport {
  bool degenerate = false;
  // Ascending eigenvalues of the translation information with rotation free [1/m^2] and
  // their unit eigenvectors (columns, world frame).
  Eigen::Vector3d translation_eigenvalues = Eigen::Vector3d::Zero();
  Eigen::Matrix3d translation_eigenvectors = Eigen::Matrix3d::Identity();
  // The same for rotation [1/rad^2], axes in the body frame (the manifold's dtheta).
  Eigen::Vector3d rotation_eigenvalues = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation_eigenvectors = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> degenerate_translation;  // world-frame unit directions
  std::vector<Eigen::Vector3d> degenerate_rotation;     // body-frame unit rotation axes
};

// information: 6x6 in the PoseManifold tangent [dp (world), dtheta (body)].
// Throws ConfigError for a configuration outside its documented ranges.
DegeneracyReport AnalyzeDegeneracy(const Eigen::Matrix<double, 6, 6>& information,
                                   const DegeneracyConfig& config);

// The projection in that tangent that removes the report's degenerate translation and rotation
// directions (I - sum u u^T): P^T H P is the information without them (Zhang et al.'s remedy).
Eigen::Matrix<double, 6, 6> NonDegenerateProjection(const DegeneracyReport& report);

// A registration's correction of a predicted pose kept in the directions the report says the
// features fix: the tangent step from `predicted` to `registered` ([dp (world), dtheta (body)],
// the PoseManifold's) projected by NonDegenerateProjection, then applied to `predicted`.
// `registered` itself when nothing is degenerate.
Eigen::Isometry3d NonDegenerateCorrection(const Eigen::Isometry3d& predicted,
                                          const Eigen::Isometry3d& registered,
                                          const DegeneracyReport& report);

}  // namespace galio
