#include "estimator/initialization/gravity_refinement.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace galio {

GravityRefinement::GravityRefinement(const GravityRefinementConfig& config, double gravity_mps2)
    : config_(config), gravity_(gravity_mps2) {}

void GravityRefinement::Add(const NavState& i, const NavState& j, const PreintegratedImu& imu) {
  Interval k;
  k.t = j.t;
  k.dt = imu.dt();
  k.R_i = i.T_world_imu.rotation();
  k.dv_world_i = j.v_world - i.v_world;
  k.dv_body = imu.CorrectedDeltaV(i.gyro_bias, imu.accel_bias_lin());
  k.J_va = imu.dv_dba();
  k.ba_lin = imu.accel_bias_lin();
  intervals_.push_back(k);
  ba_prior_ = j.accel_bias;
  while (!intervals_.empty() && intervals_.front().t < j.t - config_.history_s) intervals_.pop_front();
}

void GravityRefinement::Rotate(const Eigen::Matrix3d& R) {
  for (Interval& k : intervals_) {
    k.R_i = R * k.R_i;
    k.dv_world_i = R * k.dv_world_i;
  }
}

std::optional<GravityEstimate> GravityRefinement::MaybeSolve(double t) {
  if (!config_.enabled || t - last_solve_t_ < config_.interval_s || intervals_.size() < 50) {
    return std::nullopt;
  }
  last_solve_t_ = t;
  // Normal equations of x = [g; ba]; each row block has covariance 2 sigma_v^2 I.
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
  const double w = 1.0 / (2.0 * config_.velocity_sigma_mps * config_.velocity_sigma_mps);
  for (const Interval& k : intervals_) {
    Eigen::Matrix<double, 3, 6> A;
    A << k.dt * Eigen::Matrix3d::Identity(), k.R_i * k.J_va;
    const Eigen::Vector3d r = k.dv_world_i - k.R_i * (k.dv_body - k.J_va * k.ba_lin);
    H += w * A.transpose() * A;
    b += w * A.transpose() * r;
  }
  const double wp = 1.0 / (config_.accel_bias_prior_sigma * config_.accel_bias_prior_sigma);
  H.block<3, 3>(3, 3) += wp * Eigen::Matrix3d::Identity();
  b.tail<3>() += wp * ba_prior_;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(H);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  const Eigen::Matrix<double, 6, 1> x = ldlt.solve(b);
  const Eigen::Matrix<double, 6, 6> cov = ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  GravityEstimate e;
  e.g_world = x.head<3>();
  e.accel_bias = x.tail<3>();
  const Eigen::Vector3d up = -e.g_world.normalized();
  e.tilt_rad = std::acos(std::min(1.0, up.z()));
  // The tilt moves g sideways: its sigma is the horizontal sigma of g over |g|.
  e.tilt_sigma_rad = std::sqrt(std::max(cov(0, 0), cov(1, 1))) / gravity_;
  // The smallest rotation taking -g to +z carries no yaw about z.
  e.R_fix = Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  e.apply = e.tilt_sigma_rad < config_.max_tilt_sigma_deg * M_PI / 180.0 &&
            e.tilt_rad > config_.min_tilt_deg * M_PI / 180.0 && e.tilt_rad > 3.0 * e.tilt_sigma_rad;
  return e;
}

}  // namespace galio
