#include "estimator/mapping/map_extension.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <unordered_set>

#include "common/config_check.h"
#include "common/units.h"

namespace galio {
namespace {

// The index of the map's keyframe nearest to p among the first n, and its distance.
std::pair<int, double> Nearest(const std::vector<MapKeyframe>& keyframes, size_t n,
                               const Eigen::Vector3d& p) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const double d = (keyframes[i].T_map_imu.translation() - p).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return {best, best_d};
}

int64_t VoxelKey(const MapPoint& p, double voxel_m) {
  const auto c = [voxel_m](float x) {
    return static_cast<int64_t>(std::floor(x / voxel_m)) & 0x1fffff;  // 21 bits an axis
  };
  return (c(p.x) << 42) | (c(p.y) << 21) | c(p.z);
}

size_t MergeDense(const MapCloud& addition, double voxel_m, MapCloud* dense) {
  std::unordered_set<int64_t> taken;
  taken.reserve(dense->points.size());
  for (const MapPoint& p : dense->points) taken.insert(VoxelKey(p, voxel_m));
  size_t added = 0;
  for (const MapPoint& p : addition.points) {
    if (taken.count(VoxelKey(p, voxel_m))) continue;
    dense->points.push_back(p);
    ++added;
  }
  return added;
}

// Chains the addition's odometry edges (consecutive keyframes of a session) through the
// dropped keyframes: an edge from each kept keyframe to the next kept one of its session.
void AddChainedOdometry(const SessionMap& addition, const std::map<int, int>& new_id,
                        SessionMap* map, MapExtensionReport* report) {
  std::vector<const MapEdge*> odometry;
  for (const MapEdge& e : addition.edges) {
    if (e.kind == MapEdge::Kind::kOdometry) odometry.push_back(&e);
  }
  std::sort(odometry.begin(), odometry.end(),
            [](const MapEdge* x, const MapEdge* y) { return x->a < y->a; });
  std::optional<int> from;  // the last kept keyframe of the chain (addition id)
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 1> var = Eigen::Matrix<double, 6, 1>::Zero();
  int previous_b = -1;
  for (const MapEdge* e : odometry) {
    if (e->a != previous_b) {  // a new chain (another session, or a gap in it)
      from.reset();
    }
    previous_b = e->b;
    if (!from) {
      if (!new_id.count(e->a)) continue;  // the chain starts at the first kept keyframe
      from = e->a;
      T.setIdentity();
      var.setZero();
    }
    T = T * e->T_a_b;
    var += e->sigma.cwiseAbs2();
    if (!new_id.count(e->b)) continue;
    MapEdge out;
    out.kind = MapEdge::Kind::kOdometry;
    out.a = new_id.at(*from);
    out.b = new_id.at(e->b);
    out.T_a_b = T;
    out.sigma = var.cwiseSqrt();
    map->edges.push_back(out);
    ++report->edges_added;
    from = e->b;
    T.setIdentity();
    var.setZero();
  }
}

}  // namespace

MapExtensionReport ExtendMap(const SessionMap& addition, const std::vector<bool>& registered,
                             const MapExtensionConfig& config, SessionMap* map) {
  CheckConfigRanges(config, "MapExtensionConfig");
  if (!registered.empty() && registered.size() != addition.keyframes.size()) {
    throw std::invalid_argument("ExtendMap: one registered flag per keyframe expected");
  }
  MapExtensionReport report;
  // New ids after the map's.
  int next_session = 1, next_keyframe = 0;
  for (const MapSession& s : map->sessions) next_session = std::max(next_session, s.id + 1);
  for (const MapKeyframe& k : map->keyframes) next_keyframe = std::max(next_keyframe, k.id + 1);
  std::map<int, int> session_id;
  for (const MapSession& s : addition.sessions) {
    MapSession copy = s;
    copy.id = next_session++;
    session_id[s.id] = copy.id;
    report.sessions.push_back(copy.id);
    map->sessions.push_back(copy);
  }
  const size_t base_keyframes = map->keyframes.size();
  std::map<int, int> new_id;  // addition keyframe id -> map id, for the kept ones
  for (size_t k = 0; k < addition.keyframes.size(); ++k) {
    const MapKeyframe& f = addition.keyframes[k];
    const auto [nearest, distance] =
        Nearest(map->keyframes, base_keyframes, f.T_map_imu.translation());
    if (nearest >= 0 && distance < config.duplicate_distance_m) {
      ++report.duplicates;
      continue;
    }
    MapKeyframe copy = f;
    copy.id = next_keyframe++;
    copy.session = session_id.at(f.session);
    new_id[f.id] = copy.id;
    map->keyframes.push_back(copy);
    ++report.keyframes_added;
    if (nearest < 0 || distance > config.inter_session_radius_m) continue;
    const MapKeyframe& a = map->keyframes[nearest];
    MapEdge e;
    e.kind = MapEdge::Kind::kInterSession;
    e.a = a.id;
    e.b = copy.id;
    e.T_a_b = a.T_map_imu.inverse() * copy.T_map_imu;
    const double factor =
        registered.empty() || registered[k] ? 1.0 : config.unregistered_sigma_factor;
    e.sigma << Eigen::Vector3d::Constant(factor * config.inter_session_sigma_m),
        Eigen::Vector3d::Constant(factor * DegToRad(config.inter_session_sigma_deg));
    map->edges.push_back(e);
    ++report.inter_session_edges;
    ++report.edges_added;
  }
  AddChainedOdometry(addition, new_id, map, &report);
  for (const MapEdge& e : addition.edges) {
    if (e.kind == MapEdge::Kind::kOdometry || !new_id.count(e.a) || !new_id.count(e.b)) continue;
    MapEdge copy = e;
    copy.a = new_id.at(e.a);
    copy.b = new_id.at(e.b);
    map->edges.push_back(copy);
    ++report.edges_added;
  }
  for (const MapFix& f : addition.fixes) {
    MapFix copy = f;
    copy.session = session_id.at(f.session);
    map->fixes.push_back(copy);
  }
  report.dense_added = MergeDense(addition.dense, config.dense_voxel_m, &map->dense);
  report.georeference = EstimateGeoreference(config.georeference, map);
  return report;
}

}  // namespace galio
