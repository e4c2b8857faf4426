#include "estimator/estimator.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/stopwatch.h"
#include "common/units.h"
#include "estimator/geometry/so3.h"
#include "estimator/imu/imu_preintegration.h"
#include "estimator/initialization/gravity_alignment.h"
#include "estimator/registration/degeneracy.h"

namespace galio {
namespace {

// The mean gyro reading within 10 ms of t (a few samples, to average the white noise down
// for the lateral-velocity constraint); nullopt when there is none.
std::optional<Eigen::Vector3d> GyroAround(const std::vector<ImuSample>& imu, double t) {
  constexpr double kHalfWindow = 0.01;  // [s]
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (auto it = imu.rbegin(); it != imu.rend() && it->t >= t - kHalfWindow; ++it) {
    if (it->t <= t + kHalfWindow) {
      sum += it->gyro;
      ++n;
    }
  }
  if (n == 0) return std::nullopt;
  return sum / n;
}

using Clock = std::chrono::steady_clock;

// Moves along a constant body-frame twist (v_body, omega) from T for dt seconds.
Eigen::Isometry3d Extrapolate(const Eigen::Isometry3d& T, const Vector6d& twist, double dt) {
  return T * ToIsometry(ExpSE3(twist * dt));
}

// Body-frame twist per second that takes `from` to `to`.
Vector6d TwistBetween(const NavState& from, const NavState& to) {
  const double dt = to.t - from.t;
  if (dt <= 0) return Vector6d::Zero();
  return LogSE3((from.T_world_imu.inverse() * to.T_world_imu).matrix()) / dt;
}

// Moving start: LiDAR-only scans before the IMU takes over (velocity comes from them).
constexpr int kBootstrapScans = 10;

RegistrationGateLimits GateLimits(const EstimatorConfig& config) {
  RegistrationGateLimits limits;
  limits.translation_m = config.gate_translation_m;
  limits.rotation_deg = config.gate_rotation_deg;
  limits.growth_mps = config.gate_growth_mps;
  limits.growth_deg_per_s = config.gate_growth_deg_per_s;
  return limits;
}

}  // namespace

const char* EstimatorStatusName(EstimatorStatus s) {
  switch (s) {
    case EstimatorStatus::kInitializing:
      return "initializing";
    case EstimatorStatus::kTracking:
      return "tracking";
    case EstimatorStatus::kDegenerate:
      return "degenerate";
    case EstimatorStatus::kRegistrationFailed:
      return "registration_failed";
    case EstimatorStatus::kRecovered:
      return "recovered";
  }
  return "unknown";
}

Estimator::Estimator(const EstimatorConfig& config, const Eigen::Isometry3d& T_imu_lidar)
    : config_(config),
      T_imu_lidar_(T_imu_lidar),
      extractor_(config.features),
      deskewer_(T_imu_lidar),
      registration_(config.registration),
      propagator_(config.imu),
      map_(config.map),
      window_(config.window, config.imu),
      failures_(GateLimits(config), config.recovery),
      fusion_(config.imu, config.recovery),
      relevel_(config.relevel),
      moving_(config.moving, T_imu_lidar, config.features.image.num_rings),
      gaps_(config.gaps, config.imu.gap_s, config.use_imu) {}

void Estimator::AddImu(const ImuSample& sample) {
  if (!imu_.empty() && sample.t <= imu_.back().t) return;  // duplicates or reordering
  if (!imu_.empty()) gaps_.Imu(imu_.back().t, sample.t);
  imu_.push_back(sample);
}

bool Estimator::ImuCovers(double t_end, double max_step) const {
  if (imu_.empty() || imu_.front().t > state_.t || imu_.back().t < t_end) return false;
  // From the last sample at or before the state's time to the first at or after t_end.
  auto it = std::upper_bound(imu_.begin(), imu_.end(), state_.t,
                             [](double t, const ImuSample& s) { return t < s.t; });
  if (it != imu_.begin()) --it;
  for (; it + 1 != imu_.end() && it->t < t_end; ++it) {
    if ((it + 1)->t - it->t > max_step) return false;
  }
  return true;
}

void Estimator::RestartWindow() {
  SlidingWindow::RestartSigmas sigmas;
  sigmas.velocity_mps = config_.recovery.velocity_sigma_mps;
  sigmas.gyro_bias = config_.recovery.gyro_bias_sigma;
  sigmas.accel_bias = config_.recovery.accel_bias_sigma;
  sigmas.tilt_deg = config_.recovery.tilt_sigma_deg;
  window_.Restart(sigmas);
  window_.Add(state_, std::nullopt, std::nullopt, Eigen::Matrix<double, 6, 6>::Zero());
}

std::optional<ScanEstimate> Estimator::AddScan(const LidarScan& scan) {
  // 1. Front end on the raw scan.
  const auto t0 = Clock::now();
  ScanFeatures features;
  extractor_.Extract(scan, &features);
  return AddScan(scan, features, Ms(t0, Clock::now()));
}

std::optional<ScanEstimate> Estimator::AddScan(const LidarScan& scan, const ScanFeatures& features,
                                               double frontend_ms) {
  const auto t_start = Clock::now();
  Revolution r(scan);
  r.out.t = scan.t_end;
  if (!initialized_) {
    gaps_.Revolution(scan.t_start, scan.t_end, "none (initialising)");
    if (!Initialize(scan, features, &r.out)) return std::nullopt;
    r.out.total_ms = frontend_ms + Ms(t_start, Clock::now());
    return std::move(r.out);
  }
  r.fuse = config_.use_imu && !moving_start_.collecting();
  // Closer samples are no gap at all (imu.gap_s), whatever the bridging limit.
  const double bridge_s = std::max(config_.gaps.imu_bridge_max_s, config_.imu.gap_s);
  if (r.fuse && !ImuCovers(scan.t_end, bridge_s)) {  // a gap too long to bridge: the LiDAR alone
    r.fuse = false;
    imu_lost_ = true;
    gaps_.LidarOnly();
  }
  gaps_.Revolution(scan.t_start, scan.t_end,
                   r.fuse ? "imu_dead_reckoning" : "constant_velocity_prediction");
  PredictAndDeskew(features, &r);
  Register(&r);
  const auto t_registered = Clock::now();
  DetectFailure(&r);
  Fuse(&r);
  ReLevelIfDue(&r);
  RecordFused(&r);
  const auto t_window = Clock::now();
  UpdateMap(&r);
  Report(&r);
  r.out.frontend_ms = frontend_ms;
  r.out.registration_ms = Ms(t_start, t_registered);
  r.out.window_ms = Ms(t_registered, t_window);
  r.out.total_ms = frontend_ms + Ms(t_start, Clock::now());
  return std::move(r.out);
}

void Estimator::PredictAndDeskew(const ScanFeatures& features, Revolution* r) {
  last_motion_ = PredictMotion(r->scan, r->fuse, &r->predicted);
  DeskewFeatures(features, *last_motion_, r->scan.t_end, &r->registration_set, &r->map_set);
  r->out.moving = moving_.Filter(r->predicted.T_world_imu, &r->registration_set);
  moving_.Filter(r->predicted.T_world_imu, &r->map_set);
}

void Estimator::Register(Revolution* r) const {
  // With the IMU, its prediction is a prior of the registration: what the features leave
  // open stays where the IMU says (the open harbor), instead of sliding to a wrong match.
  PosePrior prior;
  prior.T_prior = r->predicted.T_world_imu;
  Eigen::Matrix<double, 6, 1> prior_info;
  prior_info << Eigen::Vector3d::Constant(std::pow(config_.prior_translation_sigma_m, -2)),
      Eigen::Vector3d::Constant(std::pow(DegToRad(config_.prior_rotation_sigma_deg), -2));
  prior.information = prior_info.asDiagonal();
  const bool use_prior = r->fuse && config_.registration_prior;
  r->reg = registration_.Register(r->registration_set, r->predicted.T_world_imu, map_,
                                  use_prior ? &prior : nullptr);
  if (r->reg.success) {
    const double weakest = r->reg.degeneracy.translation_eigenvalues.minCoeff();
    if (weakest > 0) r->out.weakest_sigma_m = 1.0 / std::sqrt(weakest);
  }
  // Zhang et al.'s remedy for degeneracy: the registration says nothing along the directions
  // it cannot observe, so the IMU alone decides them.
  r->information = r->reg.information;
  if (config_.project_degenerate) {
    const Eigen::Matrix<double, 6, 6> P = NonDegenerateProjection(r->reg.degeneracy);
    r->information = P.transpose() * r->information * P;
  }
}

void Estimator::DetectFailure(Revolution* r) {
  r->verdict = r->fuse ? failures_.Judge(r->scan.t_end, state_, r->predicted, r->reg)
                       : failures_.Unchecked(r->scan.t_end, r->reg);
  r->out.registration_offset_body = r->verdict.offset_body;
}

void Estimator::Fuse(Revolution* r) {
  const double t = r->scan.t_end;
  NavState next;
  if (r->fuse) {
    FusionInput in;
    in.t = t;
    in.state = state_;
    in.predicted = r->predicted;
    in.verdict = r->verdict;
    in.T_world_imu_registered = r->reg.T_world_imu;
    in.information = r->information;
    in.weakest_sigma_m = r->out.weakest_sigma_m;
    in.gyro = GyroAround(imu_, t);
    TakeMeasuredVelocity(t, &in);
    if (r->verdict.anchor) moving_.Clear();  // the old revolutions were placed with the drift
    if (imu_lost_ && !r->verdict.anchor) RestartWindow();
    gaps_.ImuFused(t, imu_lost_);
    imu_lost_ = false;
    FusionResult fused = fusion_.Fuse(in, imu_, &window_);
    next = fused.state;
    r->out.window_solved = fused.solved;
    r->out.fused = std::move(fused.record);
  } else {
    next = FollowLidar(r);
  }
  next.t = t;
  previous_state_ = state_;
  state_ = next;
}

void Estimator::TakeMeasuredVelocity(double t, FusionInput* in) {
  if (!pending_velocity_) return;
  const double offset = std::abs(pending_velocity_->t - t);
  if (offset <= config_.velocity_max_offset_s) {
    in->velocity_xy = pending_velocity_->v_world_xy;
    in->velocity_sigma_mps =
        std::hypot(pending_velocity_->sigma_mps, config_.velocity_offset_accel_mps2 * offset);
  }
  // Used, or too old to be near any later revolution.
  if (pending_velocity_->t <= t + config_.velocity_max_offset_s) pending_velocity_.reset();
}

NavState Estimator::FollowLidar(Revolution* r) {
  const double t = r->scan.t_end;
  NavState next = r->predicted;
  if (r->reg.success) next.T_world_imu = r->reg.T_world_imu;
  next.v_world =
      (next.T_world_imu.translation() - state_.T_world_imu.translation()) / (t - state_.t);
  if (config_.use_imu && moving_start_.collecting()) {
    next.t = t;
    // An IMU gap since the last revolution longer than the bootstrap bridges (moving_start.h).
    const bool imu_gap =
        !ImuCovers(t, std::max(config_.gaps.bootstrap_bridge_max_s, config_.imu.gap_s));
    std::vector<Eigen::Vector3d> open;
    if (r->reg.success && r->reg.degeneracy.degenerate) {
      open = r->reg.degeneracy.degenerate_translation;
    }
    const bool done = moving_start_.Add(next, r->map_set, imu_gap, std::move(open));
    if (imu_gap) gaps_.InBootstrap(state_.t, t, moving_start_.restarted());
    if (done) {
      gaps_.BootstrapEnded(t);
      Eigen::Isometry3d T_fix;
      next = FinishBootstrap(&T_fix);
      r->map_rebuilt = true;
      // The bootstrap's revolutions were reported in the unlevelled frame: they move too.
      r->out.frame_change = T_fix;
      r->out.relevelled_deg = RadToDeg(Eigen::AngleAxisd(T_fix.linear()).angle());
    }
  }
  return next;
}

void Estimator::ReLevelIfDue(Revolution* r) {
  if (!r->fuse) return;
  if (const std::optional<double> tilt_deg = relevel_.Due(state_.t, window_.tilt())) {
    r->out.frame_change = ReLevel();
    r->out.relevelled_deg = *tilt_deg;
  }
}

void Estimator::RecordFused(Revolution* r) const {
  if (!r->out.fused) return;  // the IMU is not fused (LiDAR-only, bootstrap)
  FusedRevolution& f = *r->out.fused;
  f.state = state_;
  if (r->out.frame_change) MoveRegistration(*r->out.frame_change, &f);
  f.gravity_tilt = window_.tilt();
}

void Estimator::UpdateMap(Revolution* r) {
  const bool accepted = r->verdict.accepted;
  if (r->map_rebuilt) moving_.Clear();  // the bootstrap's map and frame replace what was held
  moving_.Remember(r->scan, deskewer_.Warp(*last_motion_, r->scan.t_end), state_.T_world_imu);
  if (!r->map_rebuilt) moving_.Hold(r->map_set, state_.T_world_imu, accepted);
  for (const MovingPointFilter::Held& h : moving_.Release()) {
    if (h.insert) InsertScan(h.features_body, h.T_world_imu);
  }
  last_map_features_ = std::move(r->map_set);
  TrimImu();
}

void Estimator::Report(Revolution* r) const {
  ScanEstimate& out = r->out;
  const ScanToMapResult& reg = r->reg;
  const bool accepted = r->verdict.accepted;
  out.state = state_;
  out.status = r->verdict.anchor           ? EstimatorStatus::kRecovered
               : !accepted                 ? EstimatorStatus::kRegistrationFailed
               : reg.degeneracy.degenerate ? EstimatorStatus::kDegenerate
                                           : EstimatorStatus::kTracking;
  if (accepted && reg.degeneracy.degenerate) {
    for (const Eigen::Vector3d& u : reg.degeneracy.degenerate_translation) {
      out.degenerate_translation_body.push_back(state_.T_world_imu.rotation().transpose() * u);
    }
  }
  out.edges = static_cast<int>(r->registration_set.edges.size());
  out.poles = static_cast<int>(r->registration_set.poles.size());
  out.surfaces = static_cast<int>(r->registration_set.surfaces.size());
  out.ground = static_cast<int>(r->registration_set.ground.size());
  for (int c : reg.correspondences) out.correspondences += c;
}

bool Estimator::Initialize(const LidarScan& scan, const ScanFeatures& features, ScanEstimate* out) {
  state_ = NavState();
  state_.t = scan.t_end;
  bool moving_start = false;
  if (config_.use_imu) {
    const std::optional<GravityAlignment> a = AlignWithGravity(imu_, scan.t_end, config_.init);
    if (!a) return false;  // not enough IMU yet
    state_.T_world_imu.linear() = a->R_world_imu;
    state_.gyro_bias = a->gyro_bias;
    out->static_start = a->is_static;
    if (a->is_static) {
      window_.Add(state_, std::nullopt, std::nullopt, Eigen::Matrix<double, 6, 6>::Zero());
    } else {
      moving_start = true;
    }
  }
  // The first revolution seeds the map; at rest it needs no de-skew.
  FeatureCloud registration_set, map_set;
  last_motion_ = ScanMotion::Static(state_.T_world_imu, scan.t_start, scan.t_end);
  DeskewFeatures(features, *last_motion_, scan.t_end, &registration_set, &map_set);
  InsertScan(map_set, state_.T_world_imu);
  if (moving_start) moving_start_.Start(kBootstrapScans, state_, map_set);
  initialized_ = true;
  out->state = state_;
  out->status = EstimatorStatus::kInitializing;
  return true;
}

NavState Estimator::FinishBootstrap(Eigen::Isometry3d* T_fix) {
  const MovingStart::Levelled levelled = moving_start_.Finish(imu_, config_.imu);
  *T_fix = levelled.T_fix;
  // Re-seed the map with the levelled poses.
  map_.Clear();
  for (const MovingStart::Frame& f : levelled.frames) {
    map_.InsertScan(f.map_features, f.state.T_world_imu);
  }
  // The previous state (for this scan's bookkeeping) lives in the levelled frame too.
  const Eigen::Matrix3d R_fix = levelled.T_fix.linear();
  state_.T_world_imu = levelled.T_fix * state_.T_world_imu;
  state_.v_world = R_fix * state_.v_world;
  window_.Add(levelled.state, std::nullopt, std::nullopt, Eigen::Matrix<double, 6, 6>::Zero());
  return levelled.state;
}

ScanMotion Estimator::PredictMotion(const LidarScan& scan, bool fuse, NavState* predicted) const {
  if (!fuse) {
    // Constant velocity from the last two states (LOAM's model).
    *predicted = state_;
    predicted->t = scan.t_end;
    if (previous_state_) {
      predicted->T_world_imu = Extrapolate(
          state_.T_world_imu, TwistBetween(*previous_state_, state_), scan.t_end - state_.t);
    }
    if (config_.deskew.method == DeskewMethod::kNone || !previous_state_) {
      return ScanMotion::Static(predicted->T_world_imu, scan.t_start, scan.t_end);
    }
    return ScanMotion::ConstantVelocity({state_.t, state_.T_world_imu},
                                        {predicted->t, predicted->T_world_imu}, scan.t_start,
                                        scan.t_end, config_.deskew.table_size);
  }
  *predicted = propagator_.Propagate(state_, imu_, scan.t_end);
  if (config_.deskew.method == DeskewMethod::kNone) {
    return ScanMotion::Static(predicted->T_world_imu, scan.t_start, scan.t_end);
  }
  if (config_.deskew.method == DeskewMethod::kConstantVelocity) {
    return ScanMotion::ConstantVelocity({state_.t, state_.T_world_imu},
                                        {predicted->t, predicted->T_world_imu}, scan.t_start,
                                        scan.t_end, config_.deskew.table_size);
  }
  // Spline knots from IMU propagation; beyond the propagated span, the state's own twist.
  const double dt = config_.deskew.knot_spacing_s;
  const double t_first = std::min(state_.t, scan.t_start) - 2.0 * dt;
  const int n = static_cast<int>(std::ceil((scan.t_end + 2.0 * dt - t_first) / dt)) + 1;
  const Eigen::Vector3d omega = imu_.back().gyro - state_.gyro_bias;
  Vector6d twist_state, twist_predicted;
  twist_state << state_.T_world_imu.rotation().transpose() * state_.v_world, omega;
  twist_predicted << predicted->T_world_imu.rotation().transpose() * predicted->v_world, omega;
  Trajectory knots;
  knots.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double t = t_first + k * dt;
    Eigen::Isometry3d T;
    if (t <= state_.t) {
      T = Extrapolate(state_.T_world_imu, twist_state, t - state_.t);
    } else if (t >= scan.t_end) {
      T = Extrapolate(predicted->T_world_imu, twist_predicted, t - scan.t_end);
    } else {
      T = propagator_.Propagate(state_, imu_, t).T_world_imu;
    }
    knots.push_back({t, T});
  }
  return ScanMotion::FromSplinePoses(knots, scan.t_start, scan.t_end, config_.deskew.table_size);
}

void Estimator::DeskewFeatures(const ScanFeatures& features, const ScanMotion& motion, double t_ref,
                               FeatureCloud* for_registration, FeatureCloud* for_map) const {
  const ScanWarp warp = deskewer_.Warp(motion, t_ref);
  const double t_start = features.t_start;
  auto convert = [&](const std::vector<FeaturePoint>& in, std::vector<Eigen::Vector3d>* out) {
    out->clear();
    out->reserve(in.size());
    for (const FeaturePoint& f : in) {
      out->push_back(warp(f.p, t_start + f.time));
    }
  };
  convert(features.edges, &for_map->edges);
  convert(features.poles, &for_registration->poles);
  for_registration->edges = for_map->edges;
  for_map->edges.insert(for_map->edges.end(), for_registration->poles.begin(),
                        for_registration->poles.end());
  convert(features.surfaces_less_flat, &for_map->surfaces);
  convert(features.ground, &for_map->ground);
  if (config_.register_less_flat) {
    for_registration->surfaces = for_map->surfaces;
  } else {
    convert(features.surfaces, &for_registration->surfaces);
  }
  // Thousands of road points add cost, not information: subsample them evenly.
  const size_t n_ground = for_map->ground.size();
  const size_t max_ground = static_cast<size_t>(config_.max_ground_features);
  for_registration->ground.clear();
  if (n_ground <= max_ground) {
    for_registration->ground = for_map->ground;
  } else if (max_ground > 0) {
    for_registration->ground.reserve(max_ground);
    for (size_t k = 0; k < max_ground; ++k) {
      for_registration->ground.push_back(for_map->ground[k * n_ground / max_ground]);
    }
  }
}

Eigen::Isometry3d Estimator::ReLevel() {
  const Eigen::Vector2d tilt = window_.tilt();
  const Eigen::Matrix3d R_fix = ReLevelRotation(tilt);
  const Eigen::Vector3d pivot = state_.T_world_imu.translation();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_fix;
  T.translation() = pivot - R_fix * pivot;
  map_.Transform(T);
  moving_.Transform(T);
  window_.Transform(T, -tilt);
  state_ = window_.newest();
  if (previous_state_) {
    previous_state_->T_world_imu = T * previous_state_->T_world_imu;
    previous_state_->v_world = R_fix * previous_state_->v_world;
  }
  return T;
}

void Estimator::InsertScan(const FeatureCloud& features_body,
                           const Eigen::Isometry3d& T_world_imu) {
  map_.InsertScan(features_body, T_world_imu);
  map_.RemoveFarFrom(T_world_imu.translation());
}

void Estimator::TrimImu() {
  // Keep a little history before the state (knots and interpolation reach back there).
  const double keep_from = state_.t - 1.0;
  const auto it = std::lower_bound(imu_.begin(), imu_.end(), keep_from,
                                   [](const ImuSample& s, double t) { return s.t < t; });
  if (it != imu_.begin()) imu_.erase(imu_.begin(), it);
}

}  // namespace galio
