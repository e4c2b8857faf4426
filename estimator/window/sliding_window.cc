#include "estimator/window/sliding_window.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "common/units.h"
#include "estimator/factors/horizontal_velocity_factor.h"
#include "estimator/factors/imu_gravity_factor.h"
#include "estimator/factors/imu_preintegration_factor.h"
#include "estimator/factors/lateral_velocity_factor.h"
#include "estimator/factors/pose_manifold.h"
#include "estimator/factors/pose_prior_factor.h"
#include "estimator/factors/speed_bias_prior_factor.h"
#include "estimator/window/marginalization.h"

namespace galio {
namespace {

// The LiDAR pose factor's robust loss, in the window and when it is marginalised.
constexpr double kLidarHuberScale = 3.0;
// The measured velocity's (a Doppler velocity can be off in a multipath burst): beyond three
// sigma it pulls with a constant force, so a few of them bring back a drifted state.
constexpr double kVelocityHuberScale = 3.0;

}  // namespace

struct SlidingWindow::State {
  double t = 0;
  double pose[7];
  double speed_bias[9];
  std::optional<PreintegratedImu> imu;  // from the previous state
  std::optional<Eigen::Isometry3d> lidar_pose;
  Eigen::Matrix<double, 6, 6> lidar_sqrt_info = Eigen::Matrix<double, 6, 6>::Zero();
  std::optional<Eigen::Vector3d> gyro;  // [rad/s] at t, for the lateral-velocity constraint
  std::optional<Eigen::Vector2d> v_xy;  // [m/s] a measured horizontal velocity (world frame)
  double v_sigma_mps = 0;               // its sigma per axis
};

SlidingWindow::SlidingWindow(const WindowConfig& config, const ImuNoiseConfig& noise)
    : config_(config), noise_(noise) {}

SlidingWindow::~SlidingWindow() = default;

Eigen::Matrix<double, 6, 6> SlidingWindow::LidarSqrtInformation(
    const Eigen::Matrix<double, 6, 6>& info) const {
  // Scale, then cap each eigenvalue so no direction is trusted beyond the floors: thousands
  // of matched points share the map's and the de-skew's errors, so J^T J is overconfident.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(
      0.5 * config_.lidar_information_scale * (info + info.transpose()));
  const double max_t = 1.0 / std::pow(config_.lidar_min_translation_sigma_m, 2);
  const double max_r = 1.0 / std::pow(DegToRad(config_.lidar_min_rotation_sigma_deg), 2);
  Eigen::Matrix<double, 6, 1> values = eig.eigenvalues();
  for (int i = 0; i < 6; ++i) {
    const Eigen::Matrix<double, 6, 1> u = eig.eigenvectors().col(i);
    // Mixed directions get the cap of the part they mostly move.
    const double cap = u.head<3>().squaredNorm() >= 0.5 ? max_t : max_r;
    values[i] = std::min(std::max(values[i], 0.0), cap);
  }
  return values.cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
}

void SlidingWindow::Add(const NavState& initial, std::optional<PreintegratedImu> imu,
                        const std::optional<Eigen::Isometry3d>& lidar_pose,
                        const Eigen::Matrix<double, 6, 6>& information,
                        const std::optional<Eigen::Vector3d>& gyro) {
  auto s = std::make_unique<State>();
  if (config_.lateral_velocity_sigma_mps > 0) s->gyro = gyro;
  s->t = initial.t;
  NavStateToBlocks(initial, s->pose, s->speed_bias);
  s->imu = std::move(imu);
  s->lidar_pose = lidar_pose;
  if (lidar_pose) s->lidar_sqrt_info = LidarSqrtInformation(information);
  if (states_.empty() && config_.marginalize) prior_ = FirstPrior(*s);
  states_.push_back(std::move(s));
  while (states_.size() > static_cast<size_t>(config_.size)) {
    // Without a usable Schur complement the next state simply starts from no prior on its
    // own; its IMU link to the dropped state goes either way.
    if (config_.marginalize && !MarginalizeOldest()) prior_.reset();
    states_.pop_front();
    states_.front()->imu.reset();  // its predecessor left
  }
}

void SlidingWindow::Restart(const RestartSigmas& sigmas) {
  states_.clear();
  prior_.reset();
  restart_ = sigmas;
}

SpeedBiasPriorFactor::Vector9d SlidingWindow::SpeedBiasPriorSigma() const {
  SpeedBiasPriorFactor::Vector9d sigma;
  sigma << Eigen::Vector3d::Constant(config_.prior_velocity_sigma_mps),
      Eigen::Vector3d::Constant(config_.prior_gyro_bias_sigma),
      Eigen::Vector3d::Constant(config_.prior_accel_bias_sigma);
  return sigma;
}

LinearPrior SlidingWindow::FirstPrior(const State& s) const {
  LinearPrior prior;
  std::copy(s.pose, s.pose + 7, prior.pose_lin);
  std::copy(s.speed_bias, s.speed_bias + 9, prior.speed_bias_lin);
  std::copy(tilt_, tilt_ + 2, prior.tilt_lin);
  VectorPd sigma;
  sigma << Eigen::Vector3d::Constant(config_.prior_position_sigma_m),
      Eigen::Vector3d::Constant(DegToRad(config_.prior_rotation_sigma_deg)), SpeedBiasPriorSigma(),
      Eigen::Vector2d::Constant(DegToRad(config_.prior_tilt_sigma_deg));
  if (restart_) {
    sigma.segment<3>(6).setConstant(restart_->velocity_mps);
    sigma.segment<3>(9).setConstant(restart_->gyro_bias);
    sigma.segment<3>(12).setConstant(restart_->accel_bias);
    sigma.segment<2>(15).setConstant(DegToRad(restart_->tilt_deg));
  }
  prior.J = sigma.cwiseInverse().asDiagonal();
  return prior;
}

void SlidingWindow::ObserveNewestVelocity(const Eigen::Vector2d& v_world_xy, double sigma_mps) {
  if (states_.empty() || !(sigma_mps > 0) || !v_world_xy.allFinite()) return;
  states_.back()->v_xy = v_world_xy;
  states_.back()->v_sigma_mps = sigma_mps;
}

bool SlidingWindow::FixedInEveryDirection(const State& s) const {
  // The map bends where a registration leaves a direction open; where it fixes every one to
  // tilt_walk_max_sigma_m the map around is held by structure the state did not lay alone.
  if (!s.lidar_pose) return false;
  const Eigen::Matrix<double, 6, 6> info = s.lidar_sqrt_info.transpose() * s.lidar_sqrt_info;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(info.topLeftCorner<3, 3>());
  return eig.eigenvalues().minCoeff() >= std::pow(config_.tilt_walk_max_sigma_m, -2);
}

bool SlidingWindow::MarginalizeOldest() {
  State& drop = *states_[0];
  State& keep = *states_[1];
  if (!keep.imu) return false;  // nothing would tie the kept state to what the dropped one knew
  Marginalizer m;
  using Slot = Marginalizer::Slot;
  if (prior_) {
    const MarginalPriorFactor f(*prior_);
    if (!m.Add(f, nullptr,
               {{drop.pose, Slot::kDropPose},
                {drop.speed_bias, Slot::kDropSpeedBias},
                {tilt_, Slot::kTilt}})) {
      return false;
    }
  }
  if (drop.lidar_pose) {
    const PosePriorFactor f(*drop.lidar_pose, drop.lidar_sqrt_info);
    const ceres::HuberLoss loss(kLidarHuberScale);
    if (!m.Add(f, &loss, {{drop.pose, Slot::kDropPose}})) return false;
  }
  if (drop.gyro) {
    const LateralVelocityFactor f(config_.rear_axle_in_imu_m, *drop.gyro,
                                  config_.lateral_velocity_sigma_mps);
    if (!m.Add(f, nullptr,
               {{drop.pose, Slot::kDropPose}, {drop.speed_bias, Slot::kDropSpeedBias}})) {
      return false;
    }
  }
  if (drop.v_xy) {
    const HorizontalVelocityFactor f(*drop.v_xy, drop.v_sigma_mps);
    const ceres::HuberLoss loss(kVelocityHuberScale);
    if (!m.Add(f, &loss, {{drop.speed_bias, Slot::kDropSpeedBias}})) return false;
  }
  const ImuGravityFactor imu(*keep.imu);
  if (!m.Add(imu, nullptr,
             {{drop.pose, Slot::kDropPose},
              {drop.speed_bias, Slot::kDropSpeedBias},
              {keep.pose, Slot::kKeepPose},
              {keep.speed_bias, Slot::kKeepSpeedBias},
              {tilt_, Slot::kTilt}})) {
    return false;
  }
  prior_ = m.Marginalize(keep.pose, keep.speed_bias, tilt_);
  if (config_.tilt_random_walk_deg > 0 && !FixedInEveryDirection(drop)) {
    const double sigma = DegToRad(config_.tilt_random_walk_deg);
    prior_->AddTiltNoise(sigma * sigma * (keep.t - drop.t));
  }
  return true;
}

void SlidingWindow::RepropagateImu() {
  for (size_t i = 1; i < states_.size(); ++i) {
    State& prev = *states_[i - 1];
    State& s = *states_[i];
    if (!s.imu) continue;
    const Eigen::Vector3d bg(prev.speed_bias + 3), ba(prev.speed_bias + 6);
    if ((bg - s.imu->gyro_bias_lin()).norm() > config_.repropagate_gyro_bias ||
        (ba - s.imu->accel_bias_lin()).norm() > config_.repropagate_accel_bias) {
      s.imu->Repropagate(bg, ba);
    }
  }
}

bool SlidingWindow::Optimize() {
  if (states_.size() < 2) return true;
  RepropagateImu();
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  PoseManifold manifold;
  for (auto& s : states_) {
    problem.AddParameterBlock(s->pose, kPoseSize, &manifold);
    problem.AddParameterBlock(s->speed_bias, 9);
  }
  problem.AddParameterBlock(tilt_, kTiltSize);
  if (!config_.marginalize || !config_.estimate_gravity) problem.SetParameterBlockConstant(tilt_);
  if (config_.marginalize) {
    if (prior_) {
      problem.AddResidualBlock(MarginalPriorFactor::Create(*prior_), nullptr, states_.front()->pose,
                               states_.front()->speed_bias, tilt_);
    } else {
      problem.SetParameterBlockConstant(states_.front()->pose);
    }
  } else {
    problem.SetParameterBlockConstant(states_.front()->pose);
    const SpeedBiasPriorFactor::Vector9d mean =
        Eigen::Map<const SpeedBiasPriorFactor::Vector9d>(states_.front()->speed_bias);
    problem.AddResidualBlock(SpeedBiasPriorFactor::Create(mean, SpeedBiasPriorSigma()), nullptr,
                             states_.front()->speed_bias);
  }
  for (size_t i = 0; i < states_.size(); ++i) {
    State& s = *states_[i];
    // Unmarginalised, the oldest pose is fixed and its registration says nothing.
    if (s.lidar_pose && (i > 0 || config_.marginalize)) {
      problem.AddResidualBlock(PosePriorFactor::Create(*s.lidar_pose, s.lidar_sqrt_info),
                               new ceres::HuberLoss(kLidarHuberScale), s.pose);
    }
    if (s.gyro && (i > 0 || config_.marginalize)) {
      problem.AddResidualBlock(LateralVelocityFactor::Create(config_.rear_axle_in_imu_m, *s.gyro,
                                                             config_.lateral_velocity_sigma_mps),
                               nullptr, s.pose, s.speed_bias);
    }
    if (s.v_xy && (i > 0 || config_.marginalize)) {
      problem.AddResidualBlock(HorizontalVelocityFactor::Create(*s.v_xy, s.v_sigma_mps),
                               new ceres::HuberLoss(kVelocityHuberScale), s.speed_bias);
    }
    if (s.imu && i > 0) {
      State& prev = *states_[i - 1];
      problem.AddResidualBlock(ImuGravityFactor::Create(*s.imu), nullptr, prev.pose,
                               prev.speed_bias, s.pose, s.speed_bias, tilt_);
    }
  }
  // Keep a copy so a failed solve changes nothing.
  std::vector<std::array<double, 16>> backup;
  const double tilt_backup[2] = {tilt_[0], tilt_[1]};
  for (auto& s : states_) {
    std::array<double, 16> b;
    std::copy(s->pose, s->pose + 7, b.begin());
    std::copy(s->speed_bias, s->speed_bias + 9, b.begin() + 7);
    backup.push_back(b);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.max_num_iterations = config_.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    for (size_t i = 0; i < states_.size(); ++i) {
      std::copy(backup[i].begin(), backup[i].begin() + 7, states_[i]->pose);
      std::copy(backup[i].begin() + 7, backup[i].end(), states_[i]->speed_bias);
    }
    std::copy(tilt_backup, tilt_backup + 2, tilt_);
    return false;
  }
  return true;
}

Eigen::Vector3d SlidingWindow::gravity() const {
  return GravityFromTilt(tilt_, noise_.gravity_mps2);
}

void SlidingWindow::Transform(const Eigen::Isometry3d& T, const Eigen::Vector2d& tilt_change) {
  if (prior_) prior_->Transform(T, tilt_change);
  tilt_[0] += tilt_change.x();
  tilt_[1] += tilt_change.y();
  for (auto& s : states_) {
    NavState n = NavStateFromBlocks(s->t, s->pose, s->speed_bias);
    n.T_world_imu = T * n.T_world_imu;
    n.v_world = T.linear() * n.v_world;
    NavStateToBlocks(n, s->pose, s->speed_bias);
    if (s->lidar_pose) {
      // The registration's information is in [dp world, dtheta body]: the world part turns.
      *s->lidar_pose = T * *s->lidar_pose;
      Eigen::Matrix<double, 6, 6> R6 = Eigen::Matrix<double, 6, 6>::Identity();
      R6.block<3, 3>(0, 0) = T.linear();
      s->lidar_sqrt_info = s->lidar_sqrt_info * R6.transpose();
    }
    // A re-levelling turns by a fraction of a degree: the measurement's horizontal part turns
    // with the frame, its vertical part (none measured) is neglected.
    if (s->v_xy) *s->v_xy = (T.linear() * Eigen::Vector3d(s->v_xy->x(), s->v_xy->y(), 0)).head<2>();
  }
}

NavState SlidingWindow::at(size_t i) const {
  const State& s = *states_.at(i);
  return NavStateFromBlocks(s.t, s.pose, s.speed_bias);
}

NavState SlidingWindow::newest() const { return at(states_.size() - 1); }

}  // namespace galio
