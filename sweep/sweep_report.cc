#include "sweep/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "report/canvas.h"
#include "report/figure_decorations.h"
#include "report/line_plot.h"
#include "report/map_figure.h"
#include "report/png_writer.h"

namespace galio {
namespace {

const Eigen::Vector3f kColours[] = {
    {0.1f, 0.3f, 0.8f}, {0.85f, 0.2f, 0.1f}, {0.1f, 0.6f, 0.2f}, {0.6f, 0.2f, 0.7f}};

// Per scene, the metric's median, p10 and p90 over the runs at each value of axis `a` (all
// other axes pooled: on a grid, the figure shows the axis's marginal effect).
std::vector<PlotSeries> Bands(const SweepSpec& s, size_t a, const std::string& metric,
                              const std::vector<SweepRun>& runs,
                              const std::map<std::string, RunResult>& results) {
  std::vector<PlotSeries> series;
  for (size_t si = 0; si < s.scenes.size(); ++si) {
    std::map<double, std::vector<double>> at;
    for (const SweepRun& r : runs) {
      if (r.scene != s.scenes[si]) continue;
      const auto it = results.find(r.id);
      if (it == results.end() || it->second.status != "ok") continue;
      const auto m = it->second.metrics.find(metric);
      if (m != it->second.metrics.end() && std::isfinite(m->second)) {
        at[r.values[a]].push_back(m->second);
      }
    }
    if (at.empty()) continue;
    PlotSeries median{s.scenes[si] + ": median", {}, {}, kColours[si % 4],
                      PlotSeries::Style::kLine,  3.0};
    PlotSeries p10{s.scenes[si] + ": p10-p90", {}, {}, kColours[si % 4],
                   PlotSeries::Style::kLine,   1.0};
    PlotSeries p90{"", {}, {}, kColours[si % 4], PlotSeries::Style::kLine, 1.0};
    for (const auto& [x, v] : at) {
      for (PlotSeries* p : {&median, &p10, &p90}) p->x.push_back(x);
      median.y.push_back(Quantile(v, 0.5));
      p10.y.push_back(Quantile(v, 0.1));
      p90.y.push_back(Quantile(v, 0.9));
    }
    series.insert(series.end(), {median, p10, p90});
  }
  return series;
}

// The median of `metric` over the runs at each pair of values of axes a (columns) and b (rows)
// for one scene, as coloured cells with their numbers: the two axes' joint effect.
void HeatMap(const std::string& path, const SweepSpec& s, size_t a, size_t b,
             const std::string& metric, const std::string& scene, const std::vector<SweepRun>& runs,
             const std::map<std::string, RunResult>& results) {
  const std::vector<double>& xs = s.axes[a].values;
  const std::vector<double>& ys = s.axes[b].values;
  std::map<std::pair<size_t, size_t>, std::vector<double>> cells;
  for (const SweepRun& r : runs) {
    const auto it = results.find(r.id);
    if (r.scene != scene || it == results.end() || it->second.status != "ok") continue;
    const auto m = it->second.metrics.find(metric);
    if (m == it->second.metrics.end()) continue;
    const size_t i = std::find(xs.begin(), xs.end(), r.values[a]) - xs.begin();
    const size_t j = std::find(ys.begin(), ys.end(), r.values[b]) - ys.begin();
    cells[{i, j}].push_back(m->second);
  }
  double lo = 1e300, hi = -1e300;
  std::map<std::pair<size_t, size_t>, double> median;
  for (const auto& [ij, v] : cells) {
    const double q = Quantile(v, 0.5);
    if (!std::isfinite(q)) continue;
    median[ij] = q;
    lo = std::min(lo, q);
    hi = std::max(hi, q);
  }
  if (median.empty()) return;
  if (hi <= lo) hi = lo + 1e-9;
  const double cell = 110, left = 150, top = 70, font = 16;
  // Room on the right for the colour bar, and for the title above.
  const double width = std::max(760.0, left + cell * xs.size() + 320);
  Canvas canvas(static_cast<int>(width),
                static_cast<int>(std::max(360.0, top + cell * ys.size() + 90)),
                Eigen::Vector3f(1, 1, 1));
  const Eigen::Vector3f ink(0.1f, 0.1f, 0.1f);
  canvas.Text(metric + " (median), " + scene, {canvas.width() / 2.0, 20}, 20, ink, HAlign::kCenter,
              VAlign::kTop, true);
  for (const auto& [ij, v] : median) {
    const double x = left + cell * ij.first, y = top + cell * (ys.size() - 1 - ij.second);
    canvas.FillRect(x, y, cell, cell, HeightColour(v, lo, hi));
    char text[32];
    std::snprintf(text, sizeof(text), "%.3g", v);
    canvas.Text(text, {x + cell / 2, y + cell / 2}, font, ink, HAlign::kCenter, VAlign::kMiddle);
  }
  for (size_t i = 0; i < xs.size(); ++i) {
    canvas.Text(AxisValueText(xs[i]), {left + cell * (i + 0.5), top + cell * ys.size() + 8}, font,
                ink, HAlign::kCenter, VAlign::kTop);
  }
  for (size_t j = 0; j < ys.size(); ++j) {
    canvas.Text(AxisValueText(ys[j]), {left - 8, top + cell * (ys.size() - 0.5 - j)}, font, ink,
                HAlign::kRight, VAlign::kMiddle);
  }
  canvas.Text(s.axes[a].key, {left + cell * xs.size() / 2, top + cell * ys.size() + 40}, font, ink,
              HAlign::kCenter, VAlign::kTop);
  canvas.Text(s.axes[b].key, {20, top + cell * ys.size() / 2}, font, ink, HAlign::kCenter,
              VAlign::kTop, false, 90);
  DrawColourBar(
      &canvas, [lo, hi](double v) { return HeightColour(v, lo, hi); }, lo, hi, metric, font);
  WritePng(path, canvas.ToImage());
}

}  // namespace

void WriteSweepReport(const std::string& out, const SweepSpec& s, const std::vector<SweepRun>& runs,
                      const std::map<std::string, RunResult>& results) {
  std::filesystem::create_directories(out + "/figures");
  std::ofstream md(out + "/report.md");
  md << "# Sweep: " << s.name << "\n\n";
  if (!s.description.empty()) md << s.description << "\n\n";
  int ok = 0, failed = 0;
  for (const auto& [id, r] : results) (r.status == "ok" ? ok : failed)++;
  md << runs.size() << " runs (" << ok << " finished, " << failed << " failed or crashed) over "
     << s.scenes.size() << " scene(s) and " << s.seeds.size()
     << " seed(s) a point. Every run: `runs.csv`; per point: `summary.csv`.\n\n";
  md << "## Figures\n\nThe median over the seeds (thick) and the p10-p90 band (thin), each axis's "
        "other values pooled.\n\n";
  for (size_t a = 0; a < s.axes.size(); ++a) {
    if (!s.axes[a].tied_to.empty()) continue;
    const bool log_x = s.axes[a].values.size() > 2 && s.axes[a].values.front() > 0 &&
                       s.axes[a].values.back() / s.axes[a].values.front() > 20;
    for (const std::string& metric : s.metrics) {
      std::vector<PlotSeries> series = Bands(s, a, metric, runs, results);
      if (series.empty()) continue;
      if (log_x) {
        for (PlotSeries& p : series) {
          for (double& x : p.x) x = std::log10(x);
        }
      }
      LinePlotOptions options;
      options.title = metric + " against " + s.axes[a].key;
      options.x_label = log_x ? "log10 " + s.axes[a].key : s.axes[a].key;
      options.y_label = metric;
      const std::string name = metric + "-vs-" + s.axes[a].key + ".png";
      try {
        LinePlot(std::move(series), options).WritePng(out + "/figures/" + name);
        md << "![" << metric << " against " << s.axes[a].key << "](figures/" << name << ")\n\n";
      } catch (const std::invalid_argument& e) {
        md << "(" << name << ": no figure: " << e.what() << ")\n\n";
      }
    }
  }
  // Two free axes or more: the first two's joint effect, per metric and scene.
  std::vector<size_t> free;
  for (size_t a = 0; a < s.axes.size(); ++a) {
    if (s.axes[a].tied_to.empty()) free.push_back(a);
  }
  if (free.size() >= 2) {
    md << "## Heat maps\n\n";
    for (const std::string& metric : s.metrics) {
      for (const std::string& scene : s.scenes) {
        const std::string name = "heat-" + metric + "-" + scene + ".png";
        std::filesystem::remove(out + "/figures/" + name);  // a figure of an earlier call
        HeatMap(out + "/figures/" + name, s, free[0], free[1], metric, scene, runs, results);
        if (std::filesystem::exists(out + "/figures/" + name)) {
          md << "![" << metric << ", " << scene << "](figures/" << name << ")\n\n";
        }
      }
    }
  }
  md.close();
  if (!md) throw std::runtime_error("write failed for '" + out + "/report.md'");
}

}  // namespace galio
