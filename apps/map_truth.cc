#include "apps/map_truth.h"

#include <cmath>
#include <fstream>
#include <vector>

#include "apps/input_boundary.h"
#include "drivers/dataset/dataset_reader.h"
#include "drivers/files/tum_io.h"
#include "evaluation/alignment.h"
#include "evaluation/trajectory_metrics.h"

namespace galio {

namespace {

// The keyframes of session s with the truth at their times (empty when its truth is not
// where map.yaml says).
AssociatedPoses SessionOnTruth(const SessionMap& map, const MapSession& s) {
  const std::string path = s.dataset + "/ground_truth.tum";
  if (s.dataset.empty() || !std::ifstream(path).good()) return {};
  const Trajectory truth = ReadingInput([&] { return ReadTum(path); });
  Trajectory keyframes;
  for (const MapKeyframe& k : map.keyframes) {
    if (k.session == s.id) keyframes.push_back({k.t, k.T_map_imu});
  }
  return AssociateByTime(truth, keyframes, 0.01);
}

}  // namespace

std::string MapTruthText(const SessionMap& map) {
  const MapTruthAlignment a = AlignMapToTruth(map);
  std::string out;
  char line[256];
  double sum = 0, worst = 0;
  int n = 0;
  for (const MapSession& s : map.sessions) {
    const AssociatedPoses pairs = SessionOnTruth(map, s);
    if (pairs.t.empty()) continue;
    double session_sum = 0, session_worst = 0;
    for (size_t i = 0; i < pairs.t.size(); ++i) {
      const Eigen::Vector3d p_enu =
          map.georeference.T_enu_map * pairs.T_world_estimate[i].translation();
      const double e = (p_enu - pairs.T_world_truth[i].translation()).norm();
      session_sum += e;
      session_worst = std::max(session_worst, e);
    }
    std::snprintf(line, sizeof line,
                  "  session %d: %zu keyframes, ENU error mean %.3f m, max %.3f m\n", s.id,
                  pairs.t.size(), session_sum / pairs.t.size(), session_worst);
    out += line;
    sum += session_sum;
    n += static_cast<int>(pairs.t.size());
    worst = std::max(worst, session_worst);
  }
  std::snprintf(line, sizeof line,
                "truth: absolute ENU error of %d keyframes mean %.3f m, max %.3f m; shape "
                "(SE(3)-aligned) %.4f m RMS\n",
                n, n ? sum / n : 0.0, worst, a.rms_m);
  return line + out;
}

MapTruthAlignment AlignMapToTruth(const SessionMap& map) {
  std::vector<Eigen::Vector3d> p_map, p_world;
  MapTruthAlignment a;
  for (const MapSession& s : map.sessions) {
    const AssociatedPoses pairs = SessionOnTruth(map, s);
    if (pairs.t.empty() && !std::ifstream(s.dataset + "/ground_truth.tum").good()) continue;
    for (size_t i = 0; i < pairs.t.size(); ++i) {
      p_map.push_back(pairs.T_world_estimate[i].translation());
      p_world.push_back(pairs.T_world_truth[i].translation());
    }
    ++a.sessions;
  }
  if (a.sessions == 0) {
    throw InputError(
        "no session of the map has a dataset with ground_truth.tum where map.yaml "
        "says (simulated data only)");
  }
  if (p_map.size() < 3) {
    throw InputError("the map's keyframes do not overlap their sessions' ground truth");
  }
  // The map as the "truth" the world is aligned onto: map = R world + t.
  const Similarity3 S = AlignPositions(p_map, p_world, AlignmentMode::kSe3);
  a.T_map_world.linear() = S.R_truth_est;
  a.T_map_world.translation() = S.t_truth_est;
  double sum2 = 0;
  for (size_t i = 0; i < p_map.size(); ++i) {
    sum2 += (a.T_map_world * p_world[i] - p_map[i]).squaredNorm();
  }
  a.keyframes = static_cast<int>(p_map.size());
  a.rms_m = std::sqrt(sum2 / p_map.size());
  return a;
}

}  // namespace galio
