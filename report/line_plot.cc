#include "report/line_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace galio {
namespace {

const Eigen::Vector3f kInk(0.1f, 0.1f, 0.1f);
const Eigen::Vector3f kGrid(0.85f, 0.85f, 0.85f);
const Eigen::Vector3f kMinorGrid(0.94f, 0.94f, 0.94f);

// Axis from the data range and any fixed limits; fixed limits are kept exactly and only the
// ticks inside them are shown.
TickAxis MakeAxis(double data_lo, double data_hi, std::optional<double> lo,
                  std::optional<double> hi, int target_ticks, bool log, const char* name) {
  const double a = lo.value_or(data_lo), b = hi.value_or(data_hi);
  if (!std::isfinite(a) || !std::isfinite(b)) {
    throw std::invalid_argument(std::string("line plot: no ") + (log ? "positive" : "finite") +
                                " data for the " + name + " axis and no fixed limit");
  }
  if (lo && hi && *lo >= *hi) {
    throw std::invalid_argument(std::string("line plot: ") + name +
                                " axis minimum must be below its maximum");
  }
  if (log && ((lo && *lo <= 0) || (hi && *hi <= 0))) {
    throw std::invalid_argument(std::string("line plot: the logarithmic ") + name +
                                " axis needs positive limits");
  }
  // A fixed limit beyond the data still bounds the axis (e.g. y from 0 with all data at 0).
  TickAxis axis = log ? LogAxis(std::min(a, b), std::max(a, b))
                      : NiceAxis(std::min(a, b), std::max(a, b), target_ticks);
  if (lo) axis.lo = *lo;
  if (hi) axis.hi = *hi;
  if (axis.lo >= axis.hi) {  // all data beyond a fixed limit
    axis = log ? LogAxis(axis.lo, axis.lo) : NiceAxis(axis.lo, axis.lo, target_ticks);
  }
  const double tol = 1e-9 * (log ? axis.lo : axis.step);
  axis.ticks.erase(std::remove_if(axis.ticks.begin(), axis.ticks.end(),
                                  [&](double t) { return t < axis.lo - tol || t > axis.hi + tol; }),
                   axis.ticks.end());
  return axis;
}

// Position of v along the axis, 0 at lo and 1 at hi.
double AxisFraction(const TickAxis& axis, double v) {
  if (axis.log) return std::log10(v / axis.lo) / std::log10(axis.hi / axis.lo);
  return (v - axis.lo) / (axis.hi - axis.lo);
}

}  // namespace

LinePlot::LinePlot(std::vector<PlotSeries> series, LinePlotOptions options)
    : series_(std::move(series)), options_(std::move(options)) {
  if (options_.width_px < 200 || options_.height_px < 150 || options_.width_px > 16384 ||
      options_.height_px > 16384) {
    throw std::invalid_argument("line plot size must be 200..16384 x 150..16384 pixels");
  }
  const double inf = std::numeric_limits<double>::infinity();
  double x_lo = inf, x_hi = -inf, y_lo = inf, y_hi = -inf;
  for (const PlotSeries& s : series_) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("line plot: series '" + s.name + "' has " +
                                  std::to_string(s.x.size()) + " x values but " +
                                  std::to_string(s.y.size()) + " y values");
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (options_.y_log && !(s.y[i] > 0)) continue;
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, s.y[i]);
      y_hi = std::max(y_hi, s.y[i]);
    }
  }
  const double f = options_.font_px;
  const int x_ticks = std::max(2, static_cast<int>(options_.width_px / (7 * f)));
  const int y_ticks = std::max(2, static_cast<int>(options_.height_px / (4 * f)));
  x_axis_ = MakeAxis(x_lo, x_hi, options_.x_min, options_.x_max, x_ticks, false, "x");
  y_axis_ = MakeAxis(y_lo, y_hi, options_.y_min, options_.y_max, y_ticks, options_.y_log, "y");
  // Data on the frame would hide under it: a limit left to the data that the data come within
  // 1.5 % of the range of moves out by one step.
  if (!y_axis_.log && std::isfinite(y_lo)) {
    const double near = 0.015 * (y_axis_.hi - y_axis_.lo);
    if (!options_.y_max && y_hi > y_axis_.hi - near) {
      y_axis_.hi += y_axis_.step;
      y_axis_.ticks.push_back(y_axis_.hi);
    }
    if (!options_.y_min && y_lo < y_axis_.lo + near) {
      y_axis_.lo -= y_axis_.step;
      y_axis_.ticks.insert(y_axis_.ticks.begin(), y_axis_.lo);
    }
  }

  // Margins from the sizes of what goes in them.
  Canvas measure(1, 1, kInk);
  double y_label_w = 0;
  for (double t : y_axis_.ticks) {
    y_label_w = std::max(y_label_w, measure.TextSize(TickLabel(y_axis_, t), f).x());
  }
  const double line_h = measure.TextSize("0", f).y();
  const double pad = 0.6 * f, tick = 0.4 * f;
  const double left =
      pad + (options_.y_label.empty() ? 0 : line_h + pad) + y_label_w + 0.4 * f + tick;
  const double bottom =
      tick + 0.3 * f + line_h + (options_.x_label.empty() ? 0 : pad + line_h) + pad;
  const double top = options_.title.empty() ? 1.2 * f : 1.2 * f + 1.2 * line_h;
  const double right =
      1.5 * f + 0.5 * measure.TextSize(FormatTick(x_axis_.hi, x_axis_.step), f).x();
  area_ = Eigen::Vector4d(std::round(left), std::round(top),
                          std::round(options_.width_px - left - right),
                          std::round(options_.height_px - top - bottom));
  if (area_[2] < 20 || area_[3] < 20) {
    throw std::invalid_argument("line plot: picture too small for its labels");
  }
}

Eigen::Vector2d LinePlot::ToPixel(double x, double y) const {
  return Eigen::Vector2d(area_[0] + AxisFraction(x_axis_, x) * area_[2],
                         area_[1] + area_[3] - AxisFraction(y_axis_, y) * area_[3]);
}

bool LinePlot::Plottable(double x, double y) const {
  return std::isfinite(x) && std::isfinite(y) && (!y_axis_.log || y > 0);
}

void LinePlot::DrawAxes(Canvas* c) const {
  const double f = options_.font_px, tick = 0.4 * f;
  const double x0 = area_[0], y0 = area_[1], w = area_[2], h = area_[3];
  // Grid first, so that the frame and the data cover it.
  for (double t : x_axis_.ticks) {
    const double x = std::round(ToPixel(t, y_axis_.hi).x()) + 0.5;
    c->Polyline({{x, y0}, {x, y0 + h}}, kGrid, 1.0);
    c->Polyline({{x, y0 + h}, {x, y0 + h + tick}}, kInk, 1.0);
    c->Text(FormatTick(t, x_axis_.step), {x, y0 + h + tick + 0.3 * f}, f, kInk, HAlign::kCenter,
            VAlign::kTop);
  }
  if (y_axis_.log) {  // light lines at 2..9 x each decade
    for (double decade = y_axis_.lo; decade < y_axis_.hi * (1 - 1e-9); decade *= 10) {
      for (int m = 2; m <= 9; ++m) {
        if (m * decade > y_axis_.hi) break;
        const double y = std::round(ToPixel(x_axis_.lo, m * decade).y()) + 0.5;
        c->Polyline({{x0, y}, {x0 + w, y}}, kMinorGrid, 1.0);
      }
    }
  }
  for (double t : y_axis_.ticks) {
    const double y = std::round(ToPixel(x_axis_.lo, t).y()) + 0.5;
    c->Polyline({{x0, y}, {x0 + w, y}}, kGrid, 1.0);
    c->Polyline({{x0 - tick, y}, {x0, y}}, kInk, 1.0);
    c->Text(TickLabel(y_axis_, t), {x0 - tick - 0.4 * f, y}, f, kInk, HAlign::kRight,
            VAlign::kMiddle);
  }
  c->StrokeRect(x0 + 0.5, y0 + 0.5, w, h, kInk, 1.0);
  const double pad = 0.6 * f;
  if (!options_.x_label.empty()) {
    c->Text(options_.x_label, {x0 + 0.5 * w, options_.height_px - pad}, f, kInk, HAlign::kCenter,
            VAlign::kBottom);
  }
  if (!options_.y_label.empty()) {
    c->Text(options_.y_label, {pad, y0 + 0.5 * h}, f, kInk, HAlign::kCenter, VAlign::kTop, false,
            90.0);
  }
  if (!options_.title.empty()) {
    c->Text(options_.title, {x0 + 0.5 * w, 0.8 * f}, 1.15 * f, kInk, HAlign::kCenter, VAlign::kTop,
            true);
  }
}

RgbImage LinePlot::Render() const {
  Canvas canvas(options_.width_px, options_.height_px, Eigen::Vector3f(1, 1, 1));
  DrawAxes(&canvas);
  std::vector<std::vector<Eigen::Vector2d>> pixels(series_.size());
  std::vector<LegendEntry> legend;
  for (size_t k = 0; k < series_.size(); ++k) {
    const PlotSeries& s = series_[k];
    pixels[k].resize(s.x.size(), Eigen::Vector2d::Constant(std::nan("")));
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (Plottable(s.x[i], s.y[i])) pixels[k][i] = ToPixel(s.x[i], s.y[i]);
    }
    if (!s.name.empty()) {
      legend.push_back(
          {s.name, s.rgb,
           s.style == PlotSeries::Style::kLine ? LegendEntry::Mark::kLine : LegendEntry::Mark::kDot,
           s.width_px});
    }
  }
  canvas.Clip(area_[0] + 1, area_[1] + 1, area_[2] - 1, area_[3] - 1);
  for (size_t k = 0; k < series_.size(); ++k) {
    const PlotSeries& s = series_[k];
    if (s.style == PlotSeries::Style::kLine) {
      canvas.Polyline(pixels[k], s.rgb, s.width_px);
    } else {
      for (const Eigen::Vector2d& p : pixels[k]) canvas.Disc(p, 0.5 * s.width_px, s.rgb);
    }
  }
  canvas.ResetClip();

  Corner corner = Corner::kTopRight;
  if (options_.legend_corner) {
    corner = *options_.legend_corner;
  } else if (!legend.empty()) {
    size_t fewest = std::numeric_limits<size_t>::max();
    for (Corner c :
         {Corner::kTopRight, Corner::kTopLeft, Corner::kBottomRight, Corner::kBottomLeft}) {
      const Eigen::Vector4d box = LegendBox(canvas, legend, c, options_.font_px, area_);
      size_t hidden = 0;
      for (const auto& px : pixels) {
        for (const Eigen::Vector2d& p : px) {
          hidden += p.x() >= box[0] && p.x() <= box[0] + box[2] && p.y() >= box[1] &&
                    p.y() <= box[1] + box[3];
        }
      }
      if (hidden < fewest) {
        fewest = hidden;
        corner = c;
      }
    }
  }
  DrawLegend(&canvas, legend, corner, options_.font_px, area_);
  return canvas.ToImage();
}

void LinePlot::WritePng(const std::string& path) const { galio::WritePng(path, Render()); }

}  // namespace galio
