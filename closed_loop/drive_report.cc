#include "closed_loop/drive_report.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "report/line_plot.h"
#include "report/png_writer.h"
#include "report/top_view_mapping.h"
#include "report/trajectory_figure.h"

namespace galio {
namespace {

const Eigen::Vector3f kRouteRgb(0.55f, 0.55f, 0.55f), kTruthRgb(0.1f, 0.1f, 0.1f),
    kEstimateRgb(0.85f, 0.2f, 0.1f), kFaultRgb(1.0f, 0.6f, 0.0f), kTrackRgb(0.1f, 0.3f, 0.8f);

std::string FaultLabel(const DeviceFault& f) {
  char text[96];
  std::snprintf(text, sizeof(text), "%s %.0f-%.0f s", DeviceFaultName(f.kind).c_str(), f.t0_s,
                f.t0_s + f.duration_s);
  return text;
}

void PathsFigure(const std::string& path, const DriveSummary& s, const DriveTraces& tr) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto* points : {&tr.route, &tr.truth, &tr.estimate}) {
    for (const Eigen::Vector3d& p : *points) {
      lo = lo.cwiseMin(p.head<2>());
      hi = hi.cwiseMax(p.head<2>());
    }
  }
  if (!(lo.array() <= hi.array()).all()) return;  // nothing driven
  const TopViewMapping mapping = FitTopViewMapping(lo, hi, 1400, 1100, 20.0);
  const RgbImage background(mapping.width, mapping.height, 240, 240, 240);
  std::vector<TrackLayer> layers = {
      {"path to drive", tr.route, kRouteRgb, TrackLayer::Style::kLine, 7.0, 1.0, false},
      {"true path", tr.truth, kTruthRgb, TrackLayer::Style::kLine, 2.5, 1.0, true},
      {"galio's estimate (as the controller got it)", tr.estimate, kEstimateRgb,
       TrackLayer::Style::kLine, 2.0, 1.0, true}};
  for (const FaultReport& f : s.faults) {
    TrackLayer fault{
        "fault: " + FaultLabel(f.fault), {}, kFaultRgb, TrackLayer::Style::kDots, 6.0, 0.8, false};
    for (size_t i = 0; i < tr.truth.size(); ++i) {
      if (f.fault.Active(tr.t_truth[i])) fault.points_world.push_back(tr.truth[i]);
    }
    if (!fault.points_world.empty()) layers.push_back(fault);
  }
  TrajectoryFigureOptions options;
  options.title = "closed loop: the path, the true path and galio's estimate";
  WritePng(path, RenderTrajectoryFigure(background, mapping, layers, options).image);
}

void ErrorsFigure(const std::string& path, const DriveSummary& s, const DriveTraces& tr) {
  std::vector<PlotSeries> series;
  if (!tr.t_track.empty()) {
    series.push_back({"cross-track error of the true car", tr.t_track, tr.cross_track_m, kTrackRgb,
                      PlotSeries::Style::kLine, 2.0});
  }
  if (!tr.t_localization.empty()) {
    series.push_back({"localisation error (what the controller got)", tr.t_localization,
                      tr.localization_m, kEstimateRgb, PlotSeries::Style::kLine, 2.0});
  }
  for (const FaultReport& f : s.faults) {
    const double t1 = f.fault.duration_s > 0 ? f.fault.t0_s + f.fault.duration_s : s.simulated_s;
    series.push_back({"fault: " + FaultLabel(f.fault),
                      {f.fault.t0_s, t1},
                      {0.0, 0.0},
                      kFaultRgb,
                      PlotSeries::Style::kLine,
                      10.0});
  }
  if (series.empty()) return;
  LinePlotOptions options;
  options.title = "closed loop: errors over time (faults as bars)";
  options.x_label = "time [s]";
  options.y_label = "error [m]";
  options.y_min = 0;
  LinePlot(std::move(series), options).WritePng(path);
}

void MeasuresTable(std::ostream& md, const DriveSummary& s) {
  char row[256];
  md << "| measure | value |\n|---|---|\n";
  const auto line = [&](const char* name, const char* format, double value) {
    std::snprintf(row, sizeof(row), format, value);
    md << "| " << name << " | " << row << " |\n";
  };
  md << "| drive | " << (s.completed ? "completed" : "ended: " + s.ended_because) << " |\n";
  line("route driven", "%.1f %%", 100.0 * s.route_fraction);
  if (s.safe_stop) {
    std::snprintf(row, sizeof(row), "at %.2f s: ", s.safe_stop_t);
    md << "| safe stop | " << row << s.safe_stop_reason << " |\n";
  }
  line("cross-track error of the true car, mean", "%.3f m", s.cross_track_mean_m);
  line("cross-track error of the true car, max", "%.3f m", s.cross_track_max_m);
  line("localisation error (what the controller got), mean", "%.3f m", s.localization_mean_m);
  line("localisation error, max", "%.3f m", s.localization_max_m);
  line("final estimate (trajectory.tum) in ENU, mean error", "%.3f m", s.ape_enu_mean_m);
  line("final estimate SE(3)-aligned, mean error", "%.3f m", s.ape_se3_mean_m);
  line("final estimate SE(3)-aligned, max error", "%.3f m", s.ape_se3_max_m);
  line("final estimate, relative error over 100 m", "%.3f %%", s.rpe_100m_pct);
  std::snprintf(row, sizeof(row), "%.2f m (%s at %.1f s)%s", s.clearance_min_m,
                s.closest_obstacle.c_str(), s.clearance_t, s.collision ? ": COLLISION" : "");
  md << "| closest approach to an obstacle | " << row << " |\n";
  std::snprintf(row, sizeof(row), "%d (%d skipped), %.1f / %.1f ms median / p99", s.revolutions,
                s.skipped_revolutions, s.median_ms, s.p99_ms);
  md << "| revolutions estimated | " << row << " |\n";
  line("real time", "%.1fx", s.wall_s > 0 ? s.simulated_s / s.wall_s : 0.0);
}

void FaultsTable(std::ostream& md, const DriveSummary& s) {
  if (s.faults.empty()) return;
  md << "\n## Faults\n\n| fault | what the estimator reported |\n|---|---|\n";
  for (const FaultReport& f : s.faults) {
    md << "| " << FaultLabel(f.fault) << " | ";
    if (!f.expects_event) {
      md << "(no event expected)";
    } else if (!f.detected) {
      md << "nothing";
    } else {
      char at[48];
      std::snprintf(at, sizeof(at), "%s at %.1f s", f.kind.c_str(), f.reported_t);
      md << at << " (" << f.action << "): " << f.detail;
    }
    md << " |\n";
  }
}

}  // namespace

void WriteDriveReport(const std::string& dir, const DriveRequest& r, const DriveSummary& s,
                      const DriveTraces& traces, const std::vector<Criterion>* criteria) {
  PathsFigure(dir + "/paths.png", s, traces);
  ErrorsFigure(dir + "/errors.png", s, traces);
  std::ofstream md(dir + "/report.md");
  const Scenario* sc = r.scenario;
  md << "# Closed-loop drive" << (sc ? ": " + sc->name : "") << "\n\n";
  if (sc && !sc->description.empty()) md << sc->description << "\n\n";
  char drive[64];
  std::snprintf(drive, sizeof(drive), "%.0f s", r.duration_s);
  md << "Scene `" << r.scene << "`, seed " << r.seed << ", "
     << (r.duration_s > 0 ? drive : "the whole route") << ".\n\n";
  if (criteria) {
    md << "## Verdict: " << (AllPass(*criteria) ? "PASS" : "FAIL")
       << "\n\n| criterion | expected | measured | |\n|---|---|---|---|\n";
    for (const Criterion& c : *criteria) {
      md << "| " << c.name << " | " << c.expected << " | " << c.measured << " | "
         << (c.pass ? "pass" : "**FAIL**") << " |\n";
    }
    md << "\n";
  }
  md << "## Measures\n\n";
  MeasuresTable(md, s);
  FaultsTable(md, s);
  md << "\n## Figures\n\n![paths](paths.png)\n\n![errors](errors.png)\n";
  md.close();
  if (!md) throw std::runtime_error("write failed for '" + dir + "/report.md'");
}

}  // namespace galio
