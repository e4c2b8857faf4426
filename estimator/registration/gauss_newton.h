// A small robust Gauss-Newton solver for one pose against matched features: the same residuals
// (LidarPointToLineFactor, LidarPointToPlaneFactor) and the same robust loss, reweighted each
// iteration (IRLS), as the Ceres problem of AddFeatureResiduals(). For the six unknowns of one
// scan it does in microseconds what a general solver's bookkeeping per residual block costs
// milliseconds for; ScanToMap uses it when asked (ScanToMapConfig::solver).
#pragma once

#include <Eigen/Geometry>

#include "estimator/registration/correspondences.h"
#include "estimator/registration/feature_residuals.h"

namespace galio {

// A Gaussian prior on the pose, such as the IMU prediction: information in the PoseManifold
// tangent [dp (world), dtheta (body)] about T_prior.
struct PosePrior {
  Eigen::Isometry3d T_prior = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
};

struct GaussNewtonSummary {
  int iterations = 0;
  bool converged = false;  // the last step was below the tolerances
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

// Minimises 0.5 sum rho(|r|^2) over T_world_imu (updated in place) with steps in the
// PoseManifold tangent. A step that raises the cost is halved (up to 4 times) and the solver
// stops when one still does. Steps stop below step_translation_m and step_rotation_rad.
// With a prior, 0.5 e^T L e, e = [p - p_prior; Log(R_prior^T R)], joins the cost.
GaussNewtonSummary SolveGaussNewton(const Correspondences& matches, const RobustLossConfig& loss,
                                    int max_iterations, double step_translation_m,
                                    double step_rotation_rad, Eigen::Isometry3d* T_world_imu,
                                    const PosePrior* prior = nullptr);

}  // namespace galio
