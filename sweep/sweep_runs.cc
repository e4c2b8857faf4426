#include "sweep/sweep_runs.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <numeric>
#include <random>

namespace galio {
namespace {

// Index lists into each free axis's values: the grid, or Latin-hypercube samples (each axis's
// values split into `n` strata, one sample per stratum, the strata shuffled per axis).
std::vector<std::vector<size_t>> PointIndices(const SweepSpec& s, const std::vector<size_t>& free) {
  std::vector<std::vector<size_t>> points;
  if (s.random_points == 0) {
    // Odometer order: the last axis changes fastest.
    std::vector<size_t> idx(free.size(), 0);
    for (;;) {
      points.push_back(idx);
      int d = static_cast<int>(free.size()) - 1;
      for (; d >= 0; --d) {
        if (++idx[d] < s.axes[free[d]].values.size()) break;
        idx[d] = 0;
      }
      if (d < 0) return points;
    }
  }
  const int n = s.random_points;
  std::mt19937_64 rng(s.sampling_seed);
  std::uniform_real_distribution<double> u01(0, 1);
  points.assign(n, std::vector<size_t>(free.size(), 0));
  for (size_t d = 0; d < free.size(); ++d) {
    std::vector<int> strata(n);
    std::iota(strata.begin(), strata.end(), 0);
    std::shuffle(strata.begin(), strata.end(), rng);
    const size_t count = s.axes[free[d]].values.size();
    for (int i = 0; i < n; ++i) {
      const double f = (strata[i] + u01(rng)) / n;
      points[i][d] = std::min(count - 1, static_cast<size_t>(f * count));
    }
  }
  return points;
}

}  // namespace

std::string AxisValueText(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.10g", value);
  return text;
}

std::vector<SweepRun> ExpandRuns(const SweepSpec& s) {
  std::vector<size_t> free;
  std::map<std::string, size_t> index_of;
  for (size_t i = 0; i < s.axes.size(); ++i) {
    index_of[s.axes[i].key] = i;
    if (s.axes[i].tied_to.empty()) free.push_back(i);
  }
  std::vector<SweepRun> runs;
  const std::vector<std::vector<size_t>> points = PointIndices(s, free);
  for (size_t p = 0; p < points.size(); ++p) {
    std::vector<double> values(s.axes.size(), 0.0);
    for (size_t d = 0; d < free.size(); ++d) values[free[d]] = s.axes[free[d]].values[points[p][d]];
    for (size_t i = 0; i < s.axes.size(); ++i) {
      if (!s.axes[i].tied_to.empty())
        values[i] = s.axes[i].factor * values[index_of[s.axes[i].tied_to]];
    }
    for (const std::string& scene : s.scenes) {
      for (const uint64_t seed : s.seeds) {
        char id[128];
        std::snprintf(id, sizeof(id), "p%04zu-%s-s%llu", p, scene.c_str(),
                      static_cast<unsigned long long>(seed));
        runs.push_back({id, static_cast<int>(p), values, scene, seed});
      }
    }
  }
  return runs;
}

std::vector<std::string> DriveArguments(const SweepSpec& s, const SweepRun& r) {
  std::vector<std::string> args = {"drive"};
  if (s.run == SweepRunKind::kClosedLoop && !s.scenario.empty()) {
    args.push_back(s.scenario);
  } else {
    args.insert(args.end(), {"--scene", r.scene});
    if (s.duration_s > 0) args.insert(args.end(), {"--duration", AxisValueText(s.duration_s)});
  }
  args.insert(args.end(), {"--seed", std::to_string(r.seed), "--no-map", "--quiet", "--threads",
                           "1", "--overwrite"});
  const auto set = [&args](const std::string& assignment) {
    args.insert(args.end(), {"--set", assignment});
  };
  if (s.run != SweepRunKind::kClosedLoop) set("closed_loop.pose=truth");  // open loop
  if (s.run == SweepRunKind::kEstimateNoGps) set("closed_loop.use_gps=false");
  for (const std::string& fixed : s.sets) set(fixed);
  for (size_t i = 0; i < s.axes.size(); ++i) set(s.axes[i].key + "=" + AxisValueText(r.values[i]));
  return args;
}

}  // namespace galio
