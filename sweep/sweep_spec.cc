#include "sweep/sweep_spec.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "closed_loop/closed_loop_config.h"
#include "common/params.h"

namespace galio {
namespace {

// Reads one YAML map key by key; a key never read is an error at Finish().
class SpecMap {
 public:
  SpecMap(YAML::Node node, std::string file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
    if (node_ && !node_.IsMap()) Fail("", "must be a map");
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    std::string where = path_;
    if (!key.empty()) where += (where.empty() ? "" : ".") + key;
    throw ConfigError(file_ + ": " + (where.empty() ? "" : where + ": ") + problem);
  }
  YAML::Node Take(const std::string& key) {
    read_.insert(key);
    return node_ ? node_[key] : YAML::Node();
  }
  double Number(const std::string& key, double fallback, double lo, double hi) {
    const YAML::Node n = Take(key);
    if (!n) return fallback;
    return Check(n, key, lo, hi);
  }
  double Check(const YAML::Node& n, const std::string& key, double lo, double hi) const {
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(key, "not a number");
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      char range[96];
      std::snprintf(range, sizeof(range), "%g is out of range [%g, %g]", v, lo, hi);
      Fail(key, range);
    }
    return v;
  }
  std::string String(const std::string& key, const std::string& fallback) {
    const YAML::Node n = Take(key);
    if (!n) return fallback;
    if (!n.IsScalar()) Fail(key, "must be text");
    return n.as<std::string>();
  }
  std::vector<std::string> Strings(const std::string& key) {
    const YAML::Node n = Take(key);
    std::vector<std::string> out;
    if (!n) return out;
    if (n.IsScalar()) return {n.as<std::string>()};
    if (!n.IsSequence()) Fail(key, "must be a list");
    for (const YAML::Node& e : n) out.push_back(e.as<std::string>());
    return out;
  }
  void Finish() const {
    if (!node_) return;
    for (const auto& entry : node_) {
      const std::string key = entry.first.as<std::string>();
      if (!read_.count(key)) Fail(key, "unknown key");
    }
  }
  const std::string& file() const { return file_; }

 private:
  YAML::Node node_;
  std::string file_, path_;
  std::set<std::string> read_;
};

std::string Text(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.10g", v);
  return text;
}

// values: [..] | linear: [lo, hi, n] | log: [lo, hi, n] | tied_to: AXIS (factor: k)
SweepAxis ReadAxis(const std::string& key, const YAML::Node& node, const std::string& file) {
  SweepAxis axis;
  axis.key = key;
  SpecMap m(node, file, "axes." + key);
  const YAML::Node values = m.Take("values"), linear = m.Take("linear"), log = m.Take("log");
  axis.tied_to = m.String("tied_to", "");
  axis.factor = m.Number("factor", 1, -1e9, 1e9);
  m.Finish();
  const int given = !!values + !!linear + !!log + !axis.tied_to.empty();
  if (given != 1) m.Fail("", "give exactly one of values, linear, log or tied_to");
  if (values) {
    if (!values.IsSequence() || values.size() == 0) m.Fail("values", "must be a non-empty list");
    for (const YAML::Node& v : values) axis.values.push_back(m.Check(v, "values", -1e12, 1e12));
  }
  for (const auto& [range, is_log] : {std::pair{linear, false}, std::pair{log, true}}) {
    if (!range) continue;
    const char* name = is_log ? "log" : "linear";
    if (!range.IsSequence() || range.size() != 3) m.Fail(name, "must be [first, last, count]");
    const double a = m.Check(range[0], name, -1e12, 1e12), b = m.Check(range[1], name, -1e12, 1e12);
    const int n = static_cast<int>(m.Check(range[2], name, 1, 10000));
    if (is_log && (a <= 0 || b <= 0)) m.Fail(name, "a log range needs positive ends");
    for (int i = 0; i < n; ++i) {
      const double f = n == 1 ? 0.0 : static_cast<double>(i) / (n - 1);
      axis.values.push_back(is_log ? a * std::pow(b / a, f) : a + f * (b - a));
    }
  }
  return axis;
}

SweepRunKind ReadRunKind(SpecMap* root) {
  const std::string run = root->String("run", "estimate_gps");
  if (run == "estimate_gps") return SweepRunKind::kEstimateGps;
  if (run == "estimate_no_gps") return SweepRunKind::kEstimateNoGps;
  if (run == "closed_loop") return SweepRunKind::kClosedLoop;
  root->Fail("run", "'" + run + "' is not estimate_gps, estimate_no_gps or closed_loop");
}

// Every axis value (and fixed setting) applied to a configuration: the key must exist and the
// value be in its range, now rather than in the runs.
void CheckSettings(const SweepSpec& s, SpecMap* root) {
  DriveConfig config;
  ParamSet params = ParamSet::Of(&config);
  for (const std::string& set : s.sets) {
    try {
      params.SetAssignment(set);
    } catch (const ConfigError& e) {
      root->Fail("set", e.what());
    }
  }
  std::map<std::string, const SweepAxis*> by_key;
  for (const SweepAxis& a : s.axes) by_key[a.key] = &a;
  for (const SweepAxis& a : s.axes) {
    std::vector<double> values = a.values;
    if (!a.tied_to.empty()) {
      const auto it = by_key.find(a.tied_to);
      if (it == by_key.end()) root->Fail("axes." + a.key + ".tied_to", "no axis " + a.tied_to);
      if (!it->second->tied_to.empty()) {
        root->Fail("axes." + a.key + ".tied_to", a.tied_to + " is tied itself");
      }
      for (double v : it->second->values) values.push_back(a.factor * v);
    }
    for (double v : values) {
      try {
        params.Set(a.key, Text(v));
      } catch (const ConfigError& e) {
        root->Fail("axes." + a.key, e.what());
      }
    }
  }
}

}  // namespace

const std::vector<std::string>& SweepMetricNames() {
  static const std::vector<std::string> names = {"ape_enu_mean_m",
                                                 "ape_enu_max_m",
                                                 "ape_se3_mean_m",
                                                 "ape_se3_max_m",
                                                 "rpe_100m_pct",
                                                 "median_ms",
                                                 "p99_ms",
                                                 "diverged",
                                                 "gps_used",
                                                 "gps_rejected",
                                                 "gps_cep_m",
                                                 "gps_p95_m",
                                                 "gps_nlos_pct",
                                                 "cross_track_mean_m",
                                                 "cross_track_max_m",
                                                 "localization_max_m",
                                                 "completed",
                                                 "real_time_factor"};
  return names;
}

SweepSpec LoadSweepSpec(const std::string& file) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw ConfigError(file + ": cannot read the sweep file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ": YAML error: " + e.what());
  }
  SpecMap root(doc, file, "");
  SweepSpec s;
  s.file = file;
  s.name = root.String("name", std::filesystem::path(file).stem().string());
  s.description = root.String("description", "");
  const std::vector<std::string> scenes = root.Strings("scenes");
  if (!scenes.empty()) s.scenes = scenes;
  if (const YAML::Node seeds = root.Take("seeds")) {
    s.seeds.clear();
    if (seeds.IsScalar()) {
      const int n = static_cast<int>(root.Check(seeds, "seeds", 1, 10000));
      for (int i = 1; i <= n; ++i) s.seeds.push_back(i);
    } else {
      for (const YAML::Node& v : seeds) {
        s.seeds.push_back(static_cast<uint64_t>(root.Check(v, "seeds", 0, 4e9)));
      }
    }
    if (s.seeds.empty()) root.Fail("seeds", "no seed");
  }
  s.duration_s = root.Number("duration_s", s.duration_s, 0, 1e5);
  s.run = ReadRunKind(&root);
  s.scenario = root.String("scenario", "");
  if (s.run == SweepRunKind::kClosedLoop && !s.scenario.empty() &&
      !std::filesystem::exists(s.scenario)) {
    root.Fail("scenario", "'" + s.scenario + "' does not exist");
  }
  if (s.run != SweepRunKind::kClosedLoop && !s.scenario.empty()) {
    root.Fail("scenario", "only a closed_loop run takes a scenario");
  }
  if (const YAML::Node axes = root.Take("axes")) {
    if (!axes.IsMap() || axes.size() == 0) root.Fail("axes", "must be a map of parameter: range");
    for (const auto& entry : axes) {
      s.axes.push_back(ReadAxis(entry.first.as<std::string>(), entry.second, file));
    }
  }
  if (s.axes.empty()) root.Fail("axes", "a sweep needs at least one axis");
  if (const YAML::Node points = root.Take("points")) {
    SpecMap p(points, file, "points");
    s.random_points = static_cast<int>(p.Number("random", 0, 1, 100000));
    s.sampling_seed = static_cast<uint64_t>(p.Number("seed", 1, 0, 4e9));
    p.Finish();
  }
  if (const YAML::Node set = root.Take("set")) {
    if (!set.IsMap()) root.Fail("set", "must be a map of parameter: value");
    for (const auto& e : set)
      s.sets.push_back(e.first.as<std::string>() + "=" + e.second.as<std::string>());
  }
  s.metrics = root.Strings("metrics");
  if (s.metrics.empty()) s.metrics = {"ape_se3_mean_m", "rpe_100m_pct", "p99_ms", "diverged"};
  for (const std::string& m : s.metrics) {
    const auto& names = SweepMetricNames();
    if (std::find(names.begin(), names.end(), m) == names.end()) {
      root.Fail("metrics", "'" + m + "' is not a metric a run reports");
    }
  }
  s.diverged_m = root.Number("diverged_m", s.diverged_m, 0.01, 1e6);
  root.Finish();
  CheckSettings(s, &root);
  return s;
}

}  // namespace galio
