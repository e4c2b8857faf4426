#include "apps/session_map_recorder.h"

#include <algorithm>
#include <cmath>

#include "common/units.h"
#include "evaluation/trajectory_metrics.h"

namespace galio {
namespace {

// The index of the keyframe nearest in time to t (keyframes sorted by time).
size_t Nearest(const std::vector<double>& times, double t) {
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  if (it == times.begin()) return 0;
  if (it == times.end()) return times.size() - 1;
  const size_t i = static_cast<size_t>(it - times.begin());
  return t - times[i - 1] <= times[i] - t ? i - 1 : i;
}

// The pose at exactly time t in a trajectory sorted by time, if there is one.
std::optional<Eigen::Isometry3d> PoseAt(const Trajectory& poses, double t) {
  const auto it = std::lower_bound(poses.begin(), poses.end(), t - 1e-6,
                                   [](const StampedPose& p, double v) { return p.t < v; });
  if (it == poses.end() || std::abs(it->t - t) > 1e-6) return std::nullopt;
  return it->T_world_body;
}

// The pose at t in a trajectory sorted by time: interpolated between two, or the end pose
// within max_outside_s of either end (a fix just before the estimator's first revolution, as
// the vehicle stands at the start).
std::optional<Eigen::Isometry3d> Interpolated(const Trajectory& poses, double t,
                                              double max_outside_s = 2.0) {
  if (poses.empty()) return std::nullopt;
  const auto it = std::lower_bound(poses.begin(), poses.end(), t,
                                   [](const StampedPose& p, double v) { return p.t < v; });
  if (it == poses.end()) {
    if (t - poses.back().t > max_outside_s) return std::nullopt;
    return poses.back().T_world_body;
  }
  if (it == poses.begin()) {
    if (it->t - t > max_outside_s) return std::nullopt;
    return it->T_world_body;
  }
  return InterpolatePose(*(it - 1), *it, t);
}

// A loop joins two revolutions; on the map it joins the keyframes nearest them, through the
// final poses between each keyframe and its revolution (locally as consistent as the
// odometry, and metres at most).
void AddLoopEdges(const SessionMapInput& in, SessionMap* map) {
  std::vector<double> times;
  for (const MapKeyframe& k : map->keyframes) times.push_back(k.t);
  for (const LoopConstraint& loop : in.loops) {
    const size_t a = Nearest(times, loop.t_a), b = Nearest(times, loop.t_b);
    if (a == b) continue;
    const std::optional<Eigen::Isometry3d> Ta = PoseAt(in.final_poses, loop.t_a),
                                           Tb = PoseAt(in.final_poses, loop.t_b);
    if (!Ta || !Tb) continue;
    MapEdge e;
    e.kind = MapEdge::Kind::kLoop;
    e.a = static_cast<int>(a);
    e.b = static_cast<int>(b);
    const Eigen::Isometry3d T_ka_a = map->keyframes[a].T_map_imu.inverse() * *Ta;
    const Eigen::Isometry3d T_b_kb = Tb->inverse() * map->keyframes[b].T_map_imu;
    e.T_a_b = T_ka_a * loop.T_a_b * T_b_kb;
    const Eigen::Matrix<double, 6, 1> diagonal = loop.sqrt_information.diagonal();
    for (int k = 0; k < 6; ++k) e.sigma[k] = diagonal[k] > 0 ? 1.0 / diagonal[k] : 1.0;
    map->edges.push_back(e);
  }
}

}  // namespace

SessionMapRecorder::SessionMapRecorder(const LoopClosureConfig& keyframes,
                                       const GpsFusionConfig& odometry_sigmas)
    : config_(keyframes), sigmas_(odometry_sigmas) {}

void SessionMapRecorder::AddRevolution(double t, const Eigen::Isometry3d& T_odom_imu,
                                       const FeatureCloud& features, bool accepted) {
  if (last_position_) path_m_ += (T_odom_imu.translation() - *last_position_).norm();
  last_position_ = T_odom_imu.translation();
  // Degenerate revolutions are keyframes too, unlike the loop closer's: where the LiDAR sees
  // little (half the harbor's quay) they are all the map has for a later session to find
  // itself in and track against; their poses are the GPS-aided graph's.
  if (!accepted || path_m_ - last_keyframe_path_m_ < config_.keyframe_spacing_m) return;
  last_keyframe_path_m_ = path_m_;
  FeatureCloud kept;
  kept.edges = features.edges;
  kept.surfaces = ThinEvenly(features.surfaces, config_.max_keyframe_surfaces);
  kept.ground = ThinEvenly(features.ground, config_.max_keyframe_ground);
  keyframes_.push_back({t, T_odom_imu, std::move(kept)});
}

void SessionMapRecorder::TransformOdometry(const Eigen::Isometry3d& T) {
  for (Kept& k : keyframes_) k.T_odom_imu = T * k.T_odom_imu;
  if (last_position_) last_position_ = T * *last_position_;
}

Eigen::Matrix<double, 6, 1> SessionMapRecorder::OdometrySigma(double distance_m,
                                                              int revolutions) const {
  // The graph's odometry model per revolution, summed over the revolutions between the two
  // keyframes as independent steps.
  const double n = std::max(1, revolutions);
  const double translation = std::sqrt(n) * sigmas_.odometry_translation_sigma_m +
                             sigmas_.odometry_translation_sigma_per_m * distance_m;
  const double rotation = std::sqrt(n) * DegToRad(sigmas_.odometry_rotation_sigma_deg);
  Eigen::Matrix<double, 6, 1> s;
  s << translation, translation, translation, rotation, rotation, rotation;
  return s;
}

SessionMap SessionMapRecorder::Build(const SessionMapInput& in, MapCloud dense) const {
  SessionMap map;
  map.georeference.latitude_deg = in.latitude_deg;
  map.georeference.longitude_deg = in.longitude_deg;
  map.georeference.altitude_m = in.altitude_m;
  MapSession session;
  session.id = 1;
  session.start_time_utc = in.start_time_utc;
  session.dataset = in.dataset;
  session.galio_version = in.galio_version;
  map.sessions.push_back(session);
  std::vector<const Kept*> kept;
  for (const Kept& k : keyframes_) {
    const std::optional<Eigen::Isometry3d> T = PoseAt(in.final_poses, k.t);
    if (!T) continue;
    MapKeyframe f;
    f.id = static_cast<int>(map.keyframes.size());
    f.session = session.id;
    f.t = k.t;
    f.T_map_imu = *T;
    f.features_imu = k.features_imu;
    map.keyframes.push_back(std::move(f));
    kept.push_back(&k);
  }
  const double revolution_s =
      in.final_poses.size() > 1
          ? (in.final_poses.back().t - in.final_poses.front().t) / (in.final_poses.size() - 1)
          : 0.1;
  for (size_t i = 1; i < kept.size(); ++i) {
    MapEdge e;
    e.a = static_cast<int>(i - 1);
    e.b = static_cast<int>(i);
    e.T_a_b = kept[i - 1]->T_odom_imu.inverse() * kept[i]->T_odom_imu;
    e.sigma = OdometrySigma(e.T_a_b.translation().norm(),
                            static_cast<int>(std::lround((kept[i]->t - kept[i - 1]->t) /
                                                         std::max(revolution_s, 1e-3))));
    map.edges.push_back(e);
  }
  if (kept.size() > 1) AddLoopEdges(in, &map);
  const auto add_fix = [&](const GpsMeasurement& m, bool used) {
    const std::optional<Eigen::Isometry3d> T = Interpolated(in.final_poses, m.t);
    if (!T) return;  // before the first or after the last pose: not on the map
    MapFix f;
    f.session = session.id;
    f.t = m.t;
    f.antenna_enu = m.p_enu;
    f.antenna_map = *T * in.gnss_lever_arm_m;
    f.sigma_h_m = m.sigma_m.head<2>().maxCoeff();
    f.sigma_v_m = m.sigma_m.z();
    f.used = used;
    map.fixes.push_back(f);
  };
  if (in.fixes) {
    for (const FixRecord& r : *in.fixes) add_fix(r.measurement, r.verdict == FixVerdict::kAccepted);
  }
  if (in.measurements) {
    for (const GpsMeasurement& m : *in.measurements) add_fix(m, true);
  }
  // The georeference's uncertainty: the caller's (estimator/mapping/georeference.h).
  map.georeference.georeferenced = in.georeferenced;
  map.georeference.sigma_enu_m = Eigen::Vector3d::Constant(-1);
  map.dense = std::move(dense);
  return map;
}

}  // namespace galio
