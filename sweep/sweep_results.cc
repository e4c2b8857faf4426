#include "sweep/sweep_results.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace galio {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Number(double v) {
  if (!std::isfinite(v)) return "";
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", v);
  return text;
}

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string Field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("write failed for '" + tmp + "' (disk full?)");
  }
  std::filesystem::rename(tmp, path);
}

std::map<std::string, double> ReadDriveMetrics(const std::string& drive_json, double diverged_m) {
  YAML::Node d;  // JSON is YAML: yaml-cpp reads drive.json as it is
  try {
    d = YAML::LoadFile(drive_json);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("cannot read '" + drive_json + "': " + e.what());
  }
  std::map<std::string, double> m;
  for (const std::string& name : SweepMetricNames()) {
    if (name == "diverged") continue;
    const YAML::Node v = d[name];
    if (!v || v.IsNull()) {
      m[name] = kNaN;
    } else if (v.as<std::string>() == "true" || v.as<std::string>() == "false") {
      m[name] = v.as<bool>() ? 1.0 : 0.0;
    } else {
      m[name] = v.as<double>();
    }
  }
  const double se3_max = m["ape_se3_max_m"];
  m["diverged"] = !(se3_max <= diverged_m) ? 1.0 : 0.0;
  return m;
}

void WriteRunResult(const std::string& path, const RunResult& r) {
  YAML::Node n;
  n["id"] = r.id;
  n["status"] = r.status;
  n["exit_code"] = r.exit_code;
  n["wall_s"] = r.wall_s;
  n["peak_mb"] = r.peak_mb;
  for (const auto& [name, value] : r.metrics) {
    if (std::isfinite(value)) {
      n["metrics"][name] = value;
    } else {
      n["metrics"][name] = YAML::Node(YAML::NodeType::Null);
    }
  }
  if (!r.log_tail.empty()) n["log_tail"] = r.log_tail;
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << n;
  WriteFileAtomically(path, std::string(e.c_str()) + "\n");
}

std::optional<RunResult> ReadRunResult(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  try {
    const YAML::Node n = YAML::LoadFile(path);
    RunResult r;
    r.id = n["id"].as<std::string>();
    r.status = n["status"].as<std::string>();
    r.exit_code = n["exit_code"].as<int>();
    r.wall_s = n["wall_s"].as<double>();
    r.peak_mb = n["peak_mb"].as<double>();
    for (const auto& e : n["metrics"]) {
      r.metrics[e.first.as<std::string>()] = e.second.IsNull() ? kNaN : e.second.as<double>();
    }
    if (n["log_tail"]) r.log_tail = n["log_tail"].as<std::string>();
    return r;
  } catch (const YAML::Exception&) {
    return std::nullopt;  // a torn or foreign file: the run is made again
  }
}

void WriteRunsCsv(const std::string& path, const SweepSpec& s, const std::vector<SweepRun>& runs,
                  const std::map<std::string, RunResult>& results) {
  std::ostringstream csv;
  csv << "id";
  for (const SweepAxis& a : s.axes) csv << "," << a.key;
  csv << ",scene,seed";
  for (const std::string& m : s.metrics) csv << "," << m;
  csv << ",status,exit_code,wall_s,peak_mb\n";
  for (const SweepRun& r : runs) {
    const auto it = results.find(r.id);
    if (it == results.end()) continue;
    const RunResult& res = it->second;
    csv << r.id;
    for (double v : r.values) csv << "," << AxisValueText(v);
    csv << "," << Field(r.scene) << "," << r.seed;
    for (const std::string& m : s.metrics) {
      const auto mv = res.metrics.find(m);
      csv << "," << (mv == res.metrics.end() ? "" : Number(mv->second));
    }
    csv << "," << res.status << "," << res.exit_code << "," << Number(res.wall_s) << ","
        << Number(res.peak_mb) << "\n";
  }
  WriteFileAtomically(path, csv.str());
}

double Quantile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void WriteSummaryCsv(const std::string& path, const SweepSpec& s, const std::vector<SweepRun>& runs,
                     const std::map<std::string, RunResult>& results) {
  std::ostringstream csv;
  csv << "point";
  for (const SweepAxis& a : s.axes) csv << "," << a.key;
  csv << ",scene";
  for (const std::string& m : s.metrics) {
    for (const char* stat : {"median", "mean", "p10", "p90"}) csv << "," << m << "_" << stat;
  }
  csv << ",runs,failed,diverged\n";
  for (size_t i = 0; i < runs.size();) {
    // The runs of one point and scene lie together (ExpandRuns' order: seeds innermost).
    size_t j = i;
    while (j < runs.size() && runs[j].point == runs[i].point && runs[j].scene == runs[i].scene) ++j;
    int failed = 0, diverged = 0;
    std::map<std::string, std::vector<double>> values;
    for (size_t k = i; k < j; ++k) {
      const auto it = results.find(runs[k].id);
      if (it == results.end()) continue;
      if (it->second.status != "ok") {
        ++failed;
        continue;
      }
      const auto d = it->second.metrics.find("diverged");
      if (d != it->second.metrics.end() && d->second > 0.5) ++diverged;
      for (const std::string& m : s.metrics) {
        const auto mv = it->second.metrics.find(m);
        if (mv != it->second.metrics.end()) values[m].push_back(mv->second);
      }
    }
    csv << runs[i].point;
    for (double v : runs[i].values) csv << "," << AxisValueText(v);
    csv << "," << Field(runs[i].scene);
    for (const std::string& m : s.metrics) {
      const std::vector<double>& v = values[m];
      double sum = 0;
      int n = 0;
      for (double x : v) {
        if (std::isfinite(x)) {
          sum += x;
          ++n;
        }
      }
      csv << "," << Number(Quantile(v, 0.5)) << "," << Number(n ? sum / n : kNaN) << ","
          << Number(Quantile(v, 0.1)) << "," << Number(Quantile(v, 0.9));
    }
    csv << "," << (j - i) << "," << failed << "," << diverged << "\n";
    i = j;
  }
  WriteFileAtomically(path, csv.str());
}

}  // namespace galio
