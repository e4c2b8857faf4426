#include "estimator/gnss/gps_pose_graph.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "common/config_check.h"
#include "common/units.h"
#include "estimator/factors/pose_manifold.h"
#include "estimator/factors/pose_prior_factor.h"
#include "estimator/factors/relative_pose_factor.h"
#include "estimator/gnss/gps_pose_graph_node.h"
#include "evaluation/trajectory_metrics.h"

namespace galio {

namespace {

GpsFixGateConfig FixGateConfig(const GpsFusionConfig& config) {
  GpsFixGateConfig gate;
  gate.gate_chi2 = config.gate_chi2;
  gate.use_height = config.use_height;
  gate.prediction_sigma_m = config.prediction_sigma_m;
  gate.prediction_sigma_per_m = config.prediction_sigma_per_m;
  gate.recovery_rejections = config.recovery_rejections;
  gate.recovery_fixes = config.recovery_fixes;
  return gate;
}

}  // namespace

const char* FixVerdictName(FixVerdict v) {
  switch (v) {
    case FixVerdict::kUnused:
      return "unused";
    case FixVerdict::kPending:
      return "pending";
    case FixVerdict::kAccepted:
      return "accepted";
    case FixVerdict::kRejected:
      return "rejected";
  }
  return "unknown";
}

GpsPoseGraph::GpsPoseGraph(const GpsFusionConfig& config, const Eigen::Vector3d& lever_arm_imu)
    : config_(config), lever_arm_(lever_arm_imu), gate_(FixGateConfig(config)) {
  CheckConfigRanges(config, "GpsFusionConfig");
}

GpsPoseGraph::~GpsPoseGraph() = default;

Eigen::Isometry3d GpsPoseGraph::NodePose(size_t i) const { return PoseFromArray(nodes_[i]->x); }

Eigen::Isometry3d GpsPoseGraph::AddOdometry(double t, const Eigen::Isometry3d& T_odom_imu,
                                            StepQuality quality,
                                            const std::vector<Eigen::Vector3d>& degenerate_body) {
  if (!nodes_.empty() && t <= nodes_.back()->t) {
    throw std::invalid_argument("GpsPoseGraph: odometry times must increase");
  }
  auto node = std::make_unique<Node>();
  node->t = t;
  node->T_odom_imu = T_odom_imu;
  node->sigma_scale = quality == StepQuality::kRecovered    ? config_.recovered_sigma_scale
                      : quality == StepQuality::kFailed     ? config_.failed_sigma_scale
                      : quality == StepQuality::kDegenerate ? config_.degenerate_sigma_scale
                                                            : 1.0;
  if (quality == StepQuality::kDegenerate) {
    for (const Eigen::Vector3d& u : degenerate_body)
      node->degenerate_body.push_back(u.normalized());
  }
  if (nodes_.empty()) {
    PoseToArray(T_odom_imu, node->x);
  } else {
    const Node& prev = *nodes_.back();
    const Eigen::Isometry3d step = prev.T_odom_imu.inverse() * T_odom_imu;
    travelled_m_ += step.translation().norm();
    PoseToArray(PoseFromArray(prev.x) * step, node->x);
    // The step's translation sigma as AddOdometrySteps weighs it (its weakest direction).
    double sigma =
        node->sigma_scale * (config_.odometry_translation_sigma_m +
                             config_.odometry_translation_sigma_per_m * step.translation().norm());
    if (!node->degenerate_body.empty())
      sigma = std::max(sigma, config_.degenerate_direction_sigma_m);
    node->doubt_m = prev.doubt_m + sigma;
  }
  nodes_.push_back(std::move(node));
  return NodePose(nodes_.size() - 1);
}

size_t GpsPoseGraph::FirstNodeAtOrAfter(double t) const {
  const auto it =
      std::lower_bound(nodes_.begin(), nodes_.end(), t,
                       [](const std::unique_ptr<Node>& n, double v) { return n->t < v; });
  return static_cast<size_t>(it - nodes_.begin());
}

size_t GpsPoseGraph::NodeAt(double t) const {
  const size_t i = FirstNodeAtOrAfter(t - 1e-9);
  return i < nodes_.size() && std::abs(nodes_[i]->t - t) <= 1e-9 ? i : nodes_.size();
}

std::optional<Eigen::Isometry3d> GpsPoseGraph::PoseAt(double t) const {
  const size_t i = NodeAt(t);
  if (i == nodes_.size()) return std::nullopt;
  return NodePose(i);
}

void GpsPoseGraph::AddLoop(const LoopConstraint& loop) {
  const size_t a = NodeAt(loop.t_a), b = NodeAt(loop.t_b);
  if (a == nodes_.size() || b == nodes_.size() || !(a < b)) {
    throw std::invalid_argument("GpsPoseGraph::AddLoop: times " + std::to_string(loop.t_a) +
                                " and " + std::to_string(loop.t_b) +
                                " are not two revolutions in order");
  }
  loops_.push_back({a, b, loop});
  if (alignment_)
    Optimize(FirstNodeAtOrAfter(nodes_.back()->t - config_.horizon_s), config_.max_iterations);
}

std::vector<LoopConstraint> GpsPoseGraph::Loops() const {
  std::vector<LoopConstraint> out;
  for (const Loop& l : loops_) out.push_back(l.constraint);
  return out;
}

GpsPoseGraph::Attachment GpsPoseGraph::Attach(double t) const {
  Attachment a;
  a.node = FirstNodeAtOrAfter(t);
  const Node& n = *nodes_[a.node];
  Eigen::Isometry3d T_odom_fix = n.T_odom_imu;
  if (a.node > 0 && n.t > t) {
    const Node& p = *nodes_[a.node - 1];
    T_odom_fix = InterpolatePose({p.t, p.T_odom_imu}, {n.t, n.T_odom_imu}, t);
  }
  // The antenna at the fix's time, seen from the node's IMU frame.
  a.lever_arm = n.T_odom_imu.inverse() * T_odom_fix * lever_arm_;
  return a;
}

namespace {

// Every number of the measurement is finite and its sigmas positive. NaN compares false: a NaN
// position would pass the gate (chi2 > gate_chi2 is false) and turn the solve into NaNs.
bool Usable(const GpsMeasurement& m) {
  const bool velocity_ok =
      !m.v_enu || (m.v_enu->allFinite() && std::isfinite(m.v_sigma_mps) && m.v_sigma_mps > 0);
  return std::isfinite(m.t) && m.p_enu.allFinite() && m.sigma_m.allFinite() &&
         (m.sigma_m.array() > 0).all() && velocity_ok;
}

}  // namespace

FixVerdict GpsPoseGraph::AddFix(const GpsMeasurement& fix) {
  if (!Usable(fix)) {  // not stored: nothing of it may reach the gate or the solve
    ++invalid_;
    ++rejected_;
    return FixVerdict::kRejected;
  }
  if (nodes_.empty() || fix.t > nodes_.back()->t + 1e-9) {
    throw std::invalid_argument("GpsPoseGraph: a fix after the last odometry pose");
  }
  if (fix.t < nodes_.front()->t) {
    fixes_.push_back({fix, FixVerdict::kUnused, 0});
    attachments_.push_back({});
    return FixVerdict::kUnused;
  }
  const Attachment a = Attach(fix.t);
  fixes_.push_back({fix, FixVerdict::kPending, 0});
  attachments_.push_back(a);
  FixRecord& rec = fixes_.back();
  if (!alignment_) {
    TryAlign();
    return rec.verdict;
  }
  // Gate against the prediction (gps_fix_gate.h).
  const Eigen::Vector3d predicted = NodePose(a.node) * a.lever_arm;
  rec.chi2 = gate_.Chi2(fix, predicted, travelled_m_ - travelled_at_last_fix_m_);
  const double odometry_sigma = OdometrySigmaSinceTrusted();
  const double t_from = nodes_.back()->t - config_.horizon_s;
  // Judged wrong only on two witnesses: the odometry, and fixes that watched most of the time
  // since the last accepted one (WatchedPair): their velocities (a jump or a multipath bias
  // moves the positions, not the Doppler), or from a receiver without Doppler fixes close
  // enough together that the odometry between them is what its doubt says (the jump happened
  // between two of them, not in an unwatched stretch). Where the fixes watched too little (an
  // outage: a tunnel), the odometry alone, which may drift beyond what it claims there, is no
  // witness: a persistent disagreement is believed (doubt statistic 0: a recovery).
  // Without Doppler only a disagreement that began as a jump counts: its first fix, within
  // max_velocity_gap_s of the last accepted one, far outside the gate. An odometry drifting
  // beyond its model (a heading that turns a little every revolution) crosses the gate
  // gradually instead, and must still be corrected by the fixes.
  if (gate_.rejections_in_a_row() == 0) {
    began_as_jump_ = rec.chi2 > kJumpChi2Factor * config_.gate_chi2 &&
                     fix.t - fixes_[last_accepted_fix_].measurement.t <= config_.max_velocity_gap_s;
  }
  // The Doppler must also vouch for the odometry: an odometry whose own path strays from the
  // one the velocities integrate to is itself in doubt, however small the error it claims.
  const bool witnessed =
      WatchedSinceTrusted(began_as_jump_) >= 0.5 && !DopplerContradictsOdometrySinceTrusted();
  const double doubt_chi2 = witnessed ? gate_.DoubtChi2(fix, predicted, odometry_sigma) : 0.0;
  const GpsFixGate::Decision decision = gate_.Decide(rec.chi2, doubt_chi2);
  TrackWrongFixes(decision, fix.t, (fix.p_enu - predicted).head<2>().norm(), odometry_sigma);
  if (decision == GpsFixGate::Decision::kRejected ||
      decision == GpsFixGate::Decision::kJudgedWrong) {
    rec.verdict = FixVerdict::kRejected;
    ++rejected_;
    // Its velocity still tells how far the antenna went since the previous fix.
    if (HasVelocityPair(fixes_.size() - 1)) {
      Optimize(FirstNodeAtOrAfter(t_from), config_.max_iterations);
    }
    return rec.verdict;
  }
  if (decision == GpsFixGate::Decision::kRecovering) {
    // So many fixes disagreeing means the odometry since the last accepted one went wrong (a
    // lost registration, a map gone astray), so its steps are barely trusted.
    for (size_t i = last_accepted_node_ + 1; i < nodes_.size(); ++i) {
      nodes_[i]->sigma_scale = std::max(nodes_[i]->sigma_scale, config_.recovery_sigma_scale);
    }
  }
  last_accepted_node_ = a.node;
  last_accepted_fix_ = fixes_.size() - 1;
  rec.verdict = FixVerdict::kAccepted;
  ++accepted_;
  travelled_at_last_fix_m_ = travelled_m_;
  Optimize(FirstNodeAtOrAfter(t_from), config_.max_iterations);
  return rec.verdict;
}

void GpsPoseGraph::TryAlign() {
  if (travelled_m_ < config_.min_alignment_distance_m) return;
  std::vector<AlignmentPair> pairs;
  std::vector<size_t> which;
  for (size_t k = 0; k < fixes_.size(); ++k) {
    if (fixes_[k].verdict != FixVerdict::kPending) continue;
    const Attachment& a = attachments_[k];
    pairs.push_back({nodes_[a.node]->T_odom_imu * a.lever_arm, fixes_[k].measurement.p_enu,
                     fixes_[k].measurement.sigma_m.x()});
    which.push_back(k);
  }
  if (static_cast<int>(pairs.size()) < config_.min_alignment_fixes) return;
  std::optional<YawAlignment> al = AlignYawAndOffset(pairs);
  if (!al || al->yaw_sigma_rad > DegToRad(config_.max_alignment_yaw_sigma_deg)) return;
  // One pass of outlier rejection: fixes far from the aligned trajectory (multipath during the
  // first metres) do not enter the alignment.
  std::vector<AlignmentPair> inliers;
  std::vector<size_t> inlier_index;
  for (size_t i = 0; i < pairs.size(); ++i) {
    const Eigen::Vector3d nu = al->T_enu_odom * pairs[i].p_odom - pairs[i].p_enu;
    const Eigen::Vector3d s = fixes_[which[i]].measurement.sigma_m;
    const double chi2 = (nu.cwiseAbs2().array() / s.cwiseAbs2().array()).head<2>().sum();
    if (chi2 <= config_.gate_chi2) {
      inliers.push_back(pairs[i]);
      inlier_index.push_back(which[i]);
    } else {
      fixes_[which[i]].verdict = FixVerdict::kRejected;
      fixes_[which[i]].chi2 = chi2;
      ++rejected_;
    }
  }
  if (static_cast<int>(inliers.size()) < config_.min_alignment_fixes) return;
  al = AlignYawAndOffset(inliers);
  if (!al || al->yaw_sigma_rad > DegToRad(config_.max_alignment_yaw_sigma_deg)) return;
  // The vertical offset: the weighted mean height difference, or the start height.
  double dz = 0, wz = 0;
  for (size_t i = 0; i < inliers.size(); ++i) {
    const double w = 1.0 / std::pow(fixes_[inlier_index[i]].measurement.sigma_m.z(), 2);
    dz += w * (inliers[i].p_enu.z() - (al->T_enu_odom.linear() * inliers[i].p_odom).z());
    wz += w;
  }
  al->T_enu_odom.translation().z() = dz / wz;
  alignment_ = al;
  if (!config_.use_height) AnchorStartHeight();
  for (auto& n : nodes_) PoseToArray(al->T_enu_odom * n->T_odom_imu, n->x);
  for (size_t k : inlier_index) {
    fixes_[k].verdict = FixVerdict::kAccepted;
    ++accepted_;
    last_accepted_node_ = std::max(last_accepted_node_, attachments_[k].node);
    last_accepted_fix_ = std::max(last_accepted_fix_, k);
  }
  travelled_at_last_fix_m_ = travelled_m_;
  Optimize(0, config_.final_iterations);
}

bool GpsPoseGraph::Optimize(size_t first_free, int iterations) {
  if (nodes_.empty() || first_free >= nodes_.size()) return true;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  PoseManifold manifold;
  const size_t first = first_free > 0 ? first_free - 1 : 0;
  for (size_t i = first; i < nodes_.size(); ++i)
    problem.AddParameterBlock(nodes_[i]->x, kPoseSize, &manifold);
  if (first_free > 0) problem.SetParameterBlockConstant(nodes_[first]->x);
  AddOdometrySteps(first, &problem);
  if (!config_.use_height && alignment_) AddLevelPriors(first_free, &problem);
  int n_fixes = AddLoops(first, first_free, &manifold, &problem);
  n_fixes += AddFixPositions(first_free, &problem);
  n_fixes += AddFixDisplacements(first, &problem);
  if (n_fixes == 0) return true;
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  // Ceres writes a solution back only when it is usable; the copy makes keeping the previous
  // poses on a failure this function's promise rather than the solver's.
  std::vector<std::array<double, kPoseSize>> before(nodes_.size() - first);
  for (size_t i = first; i < nodes_.size(); ++i) {
    std::copy(nodes_[i]->x, nodes_[i]->x + kPoseSize, before[i - first].begin());
  }
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (summary.IsSolutionUsable()) return true;
  for (size_t i = first; i < nodes_.size(); ++i) {
    std::copy(before[i - first].begin(), before[i - first].end(), nodes_[i]->x);
  }
  ++failed_solves_;
  return false;
}

double GpsPoseGraph::DisplacementSigma(size_t k) const {
  const GpsMeasurement& ma = fixes_[k - 1].measurement;
  const GpsMeasurement& mb = fixes_[k].measurement;
  const double dt = mb.t - ma.t;
  return std::sqrt(0.25 * dt * dt *
                       (ma.v_sigma_mps * ma.v_sigma_mps + mb.v_sigma_mps * mb.v_sigma_mps) +
                   config_.velocity_model_sigma_m * config_.velocity_model_sigma_m);
}

bool GpsPoseGraph::WatchedPair(size_t k, bool k_joins, bool without_velocity) const {
  if (HasVelocityPair(k, k_joins)) return true;
  if (!without_velocity || k == 0 || k >= fixes_.size()) return false;
  const FixRecord& a = fixes_[k - 1];
  const FixRecord& b = fixes_[k];
  auto joined = [](FixVerdict v) {
    return v == FixVerdict::kAccepted || v == FixVerdict::kRejected;
  };
  const double dt = b.measurement.t - a.measurement.t;
  return !a.measurement.v_enu && !b.measurement.v_enu && joined(a.verdict) &&
         (k_joins || joined(b.verdict)) && dt > 0 && dt <= config_.max_velocity_gap_s;
}

double GpsPoseGraph::WatchedSinceTrusted(bool without_velocity) const {
  double covered = 0;
  for (size_t k = last_accepted_fix_ + 1; k < fixes_.size(); ++k) {
    if (WatchedPair(k, k + 1 == fixes_.size(), without_velocity))
      covered += fixes_[k].measurement.t - fixes_[k - 1].measurement.t;
  }
  const double span = fixes_.back().measurement.t - fixes_[last_accepted_fix_].measurement.t;
  return span > 0 ? covered / span : 0.0;
}

bool GpsPoseGraph::DopplerContradictsOdometrySinceTrusted() const {
  // Fix pair by fix pair: the odometry's own antenna path (the graph's is bent by the fixes'
  // noise), turned into ENU as the graph holds the first pose, against the velocities'
  // displacement. A turn makes one or two pairs disagree (the displacement assumes the velocity
  // changes linearly between fixes); a diverged odometry disagrees at nearly every pair.
  int pairs = 0, contradicting = 0;
  for (size_t k = last_accepted_fix_ + 1; k < fixes_.size(); ++k) {
    if (!HasVelocityPair(k, k + 1 == fixes_.size())) continue;
    const Attachment& a = attachments_[k - 1];
    const Attachment& b = attachments_[k];
    const Node& na = *nodes_[a.node];
    const Node& nb = *nodes_[b.node];
    const Eigen::Matrix3d R_enu_odom =
        NodePose(a.node).linear() * na.T_odom_imu.linear().transpose();
    const Eigen::Vector3d path =
        R_enu_odom * (nb.T_odom_imu * b.lever_arm - na.T_odom_imu * a.lever_arm);
    const GpsMeasurement& ma = fixes_[k - 1].measurement;
    const GpsMeasurement& mb = fixes_[k].measurement;
    const Eigen::Vector2d doppler = 0.5 * (mb.t - ma.t) * (*ma.v_enu + *mb.v_enu);
    ++pairs;
    if ((path.head<2>() - doppler).norm() > kContradictionSigmas * DisplacementSigma(k)) {
      ++contradicting;
    }
  }
  return contradicting >= kMinContradictingPairs && 2 * contradicting >= pairs;
}

double GpsPoseGraph::OdometrySigmaSinceTrusted() const {
  // Fix by fix since the last accepted one: what the doubtful steps between two fixes may have
  // drifted (summed: a drift), unless the two fixes' velocities pin that displacement better
  // (they are in the graph, rejected positions or not, so the prediction follows them; their
  // errors are independent, so those add in quadrature). The newest fix, still pending, joins
  // the graph whatever its verdict.
  double drift = 0, velocity_var = 0;
  size_t from = last_accepted_node_;
  for (size_t k = last_accepted_fix_ + 1; k < fixes_.size(); ++k) {
    const size_t to = std::max(from, attachments_[k].node);
    const double d = nodes_[to]->doubt_m - nodes_[from]->doubt_m;
    const double v = HasVelocityPair(k, k + 1 == fixes_.size()) ? DisplacementSigma(k) : d;
    if (v < d) {
      velocity_var += v * v;
    } else {
      drift += d;
    }
    from = to;
  }
  return config_.prediction_sigma_m + drift + std::sqrt(velocity_var);
}

void GpsPoseGraph::TrackWrongFixes(GpsFixGate::Decision decision, double t, double offset_m,
                                   double sigma_m) {
  using D = GpsFixGate::Decision;
  if (decision == D::kRejected || decision == D::kJudgedWrong) {
    if (gate_.rejections_in_a_row() == 1) rejection_run_start_t_ = t;
    if (decision == D::kRejected) return;
    if (!wrong_) wrong_ = WrongStretch{rejection_run_start_t_, t, 0, 0, sigma_m};
    wrong_->t_last = t;
    wrong_->fixes = gate_.rejections_in_a_row();
    wrong_->max_offset_m = std::max(wrong_->max_offset_m, offset_m);
    return;
  }
  if (!wrong_) return;
  // Accepted again: the fixes agree with the prediction, or (a recovery) the odometry has come
  // into doubt since.
  wrong_->t_last = t;
  events_.push_back(Events().back());
  if (decision == D::kRecovering) events_.back().detail += "; then accepted: odometry in doubt";
  wrong_.reset();
}

std::vector<RunEvent> GpsPoseGraph::Events() const {
  std::vector<RunEvent> out = events_;
  if (wrong_) {
    char detail[200];
    std::snprintf(detail, sizeof detail,
                  "%d fixes up to %.1f m from the LiDAR-inertial prediction (good to %.1f m)",
                  wrong_->fixes, wrong_->max_offset_m, wrong_->odometry_sigma_m);
    out.push_back(
        {wrong_->t_first, wrong_->t_last - wrong_->t_first, "gps_wrong", "rejected", detail});
  }
  return out;
}

bool GpsPoseGraph::HasVelocityPair(size_t k, bool k_joins) const {
  if (k == 0 || k >= fixes_.size()) return false;
  auto joined = [](FixVerdict v) {
    return v == FixVerdict::kAccepted || v == FixVerdict::kRejected;
  };
  const FixRecord& a = fixes_[k - 1];
  const FixRecord& b = fixes_[k];
  const double dt = b.measurement.t - a.measurement.t;
  return joined(a.verdict) && (k_joins || joined(b.verdict)) && a.measurement.v_enu &&
         b.measurement.v_enu && dt > 0 && dt <= config_.max_velocity_gap_s;
}

void GpsPoseGraph::TransformOdometry(const Eigen::Isometry3d& T) {
  for (auto& n : nodes_) {
    n->T_odom_imu = T * n->T_odom_imu;
    if (!alignment_) PoseToArray(n->T_odom_imu, n->x);
  }
  if (alignment_ && !config_.use_height) AnchorStartHeight();
}

void GpsPoseGraph::AnchorStartHeight() {
  // The estimator re-levels about its current position, so every turn moves the first pose
  // in the odometry frame (0.5 deg a kilometre away: 9 m of height); what is known is the
  // first pose's ENU height, so the vertical offset is set from where that pose now is.
  Eigen::Isometry3d& T = alignment_->T_enu_odom;
  T.translation().z() = 0;
  T.translation().z() = start_height_m_ - (T * nodes_.front()->T_odom_imu).translation().z();
}

bool GpsPoseGraph::Finish() { return !alignment_ || Optimize(0, config_.final_iterations); }

Trajectory GpsPoseGraph::Poses() const {
  Trajectory out;
  out.reserve(nodes_.size());
  for (size_t i = 0; i < nodes_.size(); ++i) out.push_back({nodes_[i]->t, NodePose(i)});
  return out;
}

Eigen::Isometry3d GpsPoseGraph::LatestPose() const {
  if (nodes_.empty()) throw std::logic_error("GpsPoseGraph: no pose yet");
  return NodePose(nodes_.size() - 1);
}

Eigen::Matrix3d GpsPoseGraph::OdometryFromEnu() const {
  if (nodes_.empty()) throw std::logic_error("GpsPoseGraph: no pose yet");
  return nodes_.back()->T_odom_imu.linear() * LatestPose().linear().transpose();
}

}  // namespace galio
