#include "apps/evaluate_command.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "apps/map_truth.h"
#include "apps/option_checks.h"
#include "common/params.h"
#include "drivers/files/atomic_file.h"
#include "drivers/files/tum_io.h"
#include "maps/map_store.h"
#include "report/json_text.h"

namespace galio {
namespace {

struct EvaluateOptions {
  std::string truth_path;
  std::string estimate_path;
  std::string json_path;
  std::string align = "se3";
  double align_first_s = 0.0;
  std::vector<double> segments_m = {100.0};
  double segment_step_m = 1.0;
  double max_gap_s = 0.1;
  std::string in_map;  // judge in this saved map's frame (map_truth.h)
};

// --- JSON: just the few shapes the result needs. ---
std::string JsonArray(const std::vector<double>& values) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + JsonNumber(values[i]);
  return out + "]";
}

// --- The readable report. ---
void PrintStatsRow(const char* name, const ErrorStats& s) {
  std::printf("%-22s %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f\n", name, s.max, s.min, s.mean, s.sd,
              s.rmse, s.median);
}

void PrintReport(const EvaluationResult& r) {
  std::printf("associated poses       %d of %d (%d outside the truth's span, %d in truth gaps)\n",
              r.associated, r.estimate_poses, r.outside_truth_span, r.in_truth_gap);
  std::printf("evaluated span         %.2f s, %.1f m of truth travel\n", r.duration_s,
              r.path_length_m);
  std::printf("alignment              %s", r.alignment.c_str());
  if (r.alignment != "none") {
    std::printf(" on %d poses", r.alignment_poses);
    if (r.align_first_s > 0) std::printf(" (first %.2f s)", r.align_first_s);
    if (r.alignment == "sim3") std::printf(", scale %.6f", r.T_truth_est.scale);
  }
  std::printf("\n\n%-22s %9s %9s %9s %9s %9s %9s\n", "absolute error", "max", "min", "mean", "SD",
              "RMSE", "median");
  PrintStatsRow("position [m]", r.position_error_m);
  PrintStatsRow("rotation [deg]", r.rotation_error_deg);
  std::printf("\n%-22s %9s %16s %22s\n", "relative error", "segments", "translation [%]",
              "rotation [deg/100 m]");
  for (const SegmentError& s : r.segments) {
    char label[32];
    std::snprintf(label, sizeof(label), "L = %.0f m", s.length_m);
    if (s.segments == 0) {
      std::printf("%-22s %9d %16s %22s\n", label, 0, "(path too short)", "-");
    } else {
      std::printf("%-22s %9d %16.3f %22.4f\n", label, s.segments, s.translation_pct,
                  s.rotation_deg_per_100m);
    }
  }
}

Trajectory ReadInput(const std::string& option, const std::string& path) {
  try {
    return ReadTum(path);
  } catch (const std::runtime_error& e) {
    throw ConfigError(option + ": " + e.what());
  }
}

void Run(const EvaluateOptions& o) {
  EvaluationConfig config;
  config.alignment = ParseAlignmentMode(o.align);  // rejects a bad option before reading any file
  config.align_first_s = o.align_first_s;
  config.segment_lengths_m = o.segments_m;
  config.segment_step_m = o.segment_step_m;
  config.max_gap_s = o.max_gap_s;
  Trajectory truth = ReadInput("--truth", o.truth_path);
  const Trajectory estimate = ReadInput("--estimate", o.estimate_path);
  if (!o.in_map.empty()) {
    // The truth brought into the map's frame: the error is then the run's in the map, the
    // map's own error included.
    MapTruthAlignment a;
    try {
      a = AlignMapToTruth(ReadSessionMap(o.in_map));
    } catch (const std::runtime_error& e) {
      throw ConfigError("--in-map " + o.in_map + ": " + e.what());
    }
    for (StampedPose& p : truth) p.T_world_body = a.T_map_world * p.T_world_body;
    std::printf("map frame              %s: %d keyframes of %d sessions on the truth, %.4f m RMS\n",
                o.in_map.c_str(), a.keyframes, a.sessions, a.rms_m);
  }

  EvaluationResult result;
  try {
    result = EvaluateTrajectory(truth, estimate, config);
  } catch (const std::runtime_error& e) {
    // Everything that can go wrong here comes from the two input files.
    throw ConfigError(o.estimate_path + " against " + o.truth_path + ": " + e.what());
  }
  std::printf("evaluate %s against %s\n", o.estimate_path.c_str(), o.truth_path.c_str());
  PrintReport(result);
  if (!o.json_path.empty()) {
    const std::string json = EvaluationJson(result, o.truth_path, o.estimate_path, o.max_gap_s);
    WriteFileAtomically(o.json_path, [&](std::ostream& out) { out << json; });
    std::printf("\nwrote %s\n", o.json_path.c_str());
  }
}

}  // namespace

std::string EvaluationJson(const EvaluationResult& r, const std::string& truth_path,
                           const std::string& estimate_path, double max_gap_s) {
  const Similarity3& S = r.T_truth_est;
  std::ostringstream o;
  o << "{\n  \"truth\": " << JsonString(truth_path)
    << ",\n  \"estimate\": " << JsonString(estimate_path) << ",\n";
  o << "  \"association\": {\"estimate_poses\": " << r.estimate_poses
    << ", \"truth_poses\": " << r.truth_poses << ", \"associated\": " << r.associated
    << ", \"outside_truth_span\": " << r.outside_truth_span
    << ", \"in_truth_gap\": " << r.in_truth_gap << ", \"max_gap_s\": " << JsonNumber(max_gap_s)
    << ", \"duration_s\": " << JsonNumber(r.duration_s)
    << ", \"path_length_m\": " << JsonNumber(r.path_length_m) << "},\n";
  o << "  \"alignment\": {\"mode\": " << JsonString(r.alignment)
    << ", \"first_s\": " << JsonNumber(r.align_first_s) << ", \"poses\": " << r.alignment_poses
    << ", \"scale\": " << JsonNumber(S.scale) << ",\n    \"R_truth_est\": [";
  for (int row = 0; row < 3; ++row) {
    const Eigen::Vector3d v = S.R_truth_est.row(row).transpose();
    o << (row ? ", " : "") << JsonArray({v.x(), v.y(), v.z()});
  }
  const Eigen::Vector3d& t = S.t_truth_est;
  o << "], \"t_truth_est_m\": " << JsonArray({t.x(), t.y(), t.z()}) << "},\n";
  o << "  \"ate\": {\"position_m\": " << JsonStats(r.position_error_m)
    << ",\n          \"rotation_deg\": " << JsonStats(r.rotation_error_deg) << "},\n";
  o << "  \"rpe\": [";
  for (size_t i = 0; i < r.segments.size(); ++i) {
    const SegmentError& s = r.segments[i];
    o << (i ? ",\n          " : "") << "{\"length_m\": " << JsonNumber(s.length_m)
      << ", \"segments\": " << s.segments
      << ", \"translation_pct\": " << JsonNumber(s.translation_pct)
      << ", \"rotation_deg_per_100m\": " << JsonNumber(s.rotation_deg_per_100m) << "}";
  }
  o << "],\n  \"series\": {\"t\": " << JsonArray(r.t)
    << ",\n             \"position_error_m\": " << JsonArray(r.position_error_series_m) << "}\n}\n";
  return o.str();
}

void AddEvaluateCommand(CLI::App* app) {
  auto options = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app->add_subcommand(
      "evaluate", "Compare an estimated trajectory with ground truth (TUM files)");
  cmd->add_option("--truth", options->truth_path, "ground-truth trajectory, TUM format")
      ->required();
  cmd->add_option("--estimate", options->estimate_path, "estimated trajectory, TUM format")
      ->required();
  cmd->add_option("--align", options->align, "alignment of the estimate: none | se3 | sim3")
      ->capture_default_str();
  cmd->add_option("--align-first", options->align_first_s,
                  "align on the first SECONDS only (0: all poses)")
      ->check(FiniteNonNegative())
      ->capture_default_str();
  cmd->add_option("--segment", options->segments_m,
                  "RPE segment lengths in m, comma separated (e.g. 50,100,200)")
      ->delimiter(',')
      ->check(FinitePositive())
      ->capture_default_str();
  cmd->add_option("--segment-step", options->segment_step_m,
                  "travel in m between RPE segment starts (0: every pose)")
      ->check(FiniteNonNegative())
      ->capture_default_str();
  cmd->add_option("--max-gap", options->max_gap_s,
                  "largest truth gap in s bridged by interpolation")
      ->check(FinitePositive())
      ->capture_default_str();
  cmd->add_option("--json", options->json_path, "also write the results as JSON to FILE");
  cmd->add_option("--in-map", options->in_map,
                  "simulated data: compare in this saved map's frame (the truth moved there by "
                  "the map's keyframes; implies --align none unless --align is given)");
  cmd->callback([options, cmd] {
    if (!options->in_map.empty() && cmd->count("--align") == 0) options->align = "none";
    Run(*options);
  });
}

}  // namespace galio
