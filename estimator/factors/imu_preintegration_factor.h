// The IMU preintegration residual between two states (Forster et al., T-RO 2017, eq. 45),
// with the bias random walk in the same factor.
//
// Parameter blocks: pose_i, speed_bias_i, pose_j, speed_bias_j (pose = [p, q] of T_world_imu
// with PoseManifold; speed-bias = [v_world, bg, ba]). With db = b_i - b_lin, the deltas corrected
// to first order (dR_c = dR Exp(J_Rg dbg), dv_c = dv + J_vg dbg + J_va dba, likewise dp_c):
//   r_R  = Log(dR_c^T R_i^T R_j)
//   r_v  = R_i^T (v_j - v_i - g dt) - dv_c
//   r_p  = R_i^T (p_j - p_i - v_i dt - g dt^2/2) - dp_c
//   r_bg = bg_j - bg_i,   r_ba = ba_j - ba_i
// whitened by S with S^T S = FullCovariance()^-1 (block-diagonal: deltas, then random walk).
//
// Jacobians in the tangent (pose: world dp, body dtheta with R Exp(dtheta)), from
// Log(E Exp(x)) ~ r + Jr^-1(r) x and (R Exp(d))^T y ~ R^T y + [R^T y]x d:
//   d r_R / d theta_i = -Jr^-1(r_R) R_j^T R_i        d r_R / d theta_j = Jr^-1(r_R)
//   d r_R / d bg_i    = -Jr^-1(r_R) Exp(-r_R) Jr(J_Rg dbg) J_Rg
//   d r_v / d theta_i = [R_i^T (v_j - v_i - g dt)]x  d r_v / d v_i = -R_i^T, d v_j = R_i^T
//   d r_v / d b_i     = -J_vb
//   d r_p / d theta_i = [R_i^T (p_j - p_i - v_i dt - g dt^2/2)]x
//   d r_p / d p_i = -R_i^T,  d p_j = R_i^T,  d v_i = -R_i^T dt,  d b_i = -J_pb
//   d r_b / d b_i = -I,  d r_b / d b_j = I.
// The pose columns are converted to Ceres' ambient form with AmbientJacobian().
//
// The deltas are linearized at the preintegration's biases; when the estimate moves far from
// them, re-run PreintegratedImu::Repropagate() and build a new factor (the caller decides).
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "estimator/imu/imu_preintegration.h"
#include "estimator/imu/nav_state.h"

namespace galio {

constexpr int kSpeedBiasSize = 9;

// A NavState as the pose and speed-bias parameter blocks, and back.
void NavStateToBlocks(const NavState& state, double* pose, double* speed_bias);
NavState NavStateFromBlocks(double t, const double* pose, const double* speed_bias);

class ImuPreintegrationFactor : public ceres::SizedCostFunction<15, 7, 9, 7, 9> {
 public:
  // Throws std::runtime_error if the covariance is not positive definite (empty interval, or a
  // zero noise density or random walk in the config).
  explicit ImuPreintegrationFactor(const PreintegratedImu& preintegrated);
  static ceres::CostFunction* Create(const PreintegratedImu& preintegrated) {
    return new ImuPreintegrationFactor(preintegrated);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  // The same with gravity g_world in place of the config's (the window's estimate of it);
  // J_g, when given, receives d residual / d g (15x3, row-major).
  bool EvaluateWithGravity(double const* const* parameters, const Eigen::Vector3d& g_world,
                           double* residuals, double** jacobians, double* J_g) const;

  const PreintegratedImu& preintegrated() const { return preintegrated_; }
  // The 15x15 S of the whitening, S^T S = FullCovariance()^-1.
  Eigen::Matrix<double, 15, 15> sqrt_information() const;

 private:
  const PreintegratedImu preintegrated_;
  const Eigen::Vector3d g_world_;
  const Eigen::Matrix<double, 9, 9> sqrt_information_deltas_;  // lower triangular
  const double sqrt_information_bg_;                           // [1/(rad/s)]
  const double sqrt_information_ba_;                           // [1/(m/s^2)]
};

}  // namespace galio
