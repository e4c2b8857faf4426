#include "sweep/sweep_report.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "report/line_plot.h"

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
  md.close();
  if (!md) throw std::runtime_error("write failed for '" + out + "/report.md'");
}

}  // namespace galio
