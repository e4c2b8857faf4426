#include "report/figure_decorations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "report/nice_ticks.h"

namespace galio {
namespace {

const Eigen::Vector3f kInk(0.08f, 0.08f, 0.08f);
const Eigen::Vector3f kPaper(1.0f, 1.0f, 1.0f);
const Eigen::Vector3f kFrame(0.55f, 0.55f, 0.55f);

const double kInset = 12.0;  // [px] between a box and the edge it sits at

// Top-left corner of a w x h box placed in `corner` of region (x, y, w, h); zero: the canvas.
Eigen::Vector2d BoxOrigin(const Canvas& c, Corner corner, double w, double h,
                          Eigen::Vector4d region = Eigen::Vector4d::Zero()) {
  if (region.isZero()) region = Eigen::Vector4d(0, 0, c.width(), c.height());
  const bool right = corner == Corner::kTopRight || corner == Corner::kBottomRight;
  const bool bottom = corner == Corner::kBottomLeft || corner == Corner::kBottomRight;
  return Eigen::Vector2d(right ? region[0] + region[2] - kInset - w : region[0] + kInset,
                         bottom ? region[1] + region[3] - kInset - h : region[1] + kInset);
}

}  // namespace

namespace {

struct LegendLayout {
  double pad, mark_w, gap, row_h, w, h;
};

LegendLayout LayOutLegend(const Canvas& canvas, const std::vector<LegendEntry>& entries,
                          double font_px) {
  LegendLayout l;
  l.pad = 0.6 * font_px;
  l.mark_w = 2.2 * font_px;
  l.gap = 0.5 * font_px;
  l.row_h = 1.45 * font_px;
  double text_w = 0;
  for (const LegendEntry& e : entries) {
    text_w = std::max(text_w, canvas.TextSize(e.label, font_px).x());
  }
  l.w = l.pad + l.mark_w + l.gap + text_w + l.pad;
  l.h = 2 * l.pad + l.row_h * entries.size();
  return l;
}

}  // namespace

Eigen::Vector4d LegendBox(const Canvas& canvas, const std::vector<LegendEntry>& entries,
                          Corner corner, double font_px, const Eigen::Vector4d& region_px) {
  if (entries.empty()) return Eigen::Vector4d::Zero();
  const LegendLayout l = LayOutLegend(canvas, entries, font_px);
  const Eigen::Vector2d o = BoxOrigin(canvas, corner, l.w, l.h, region_px);
  return Eigen::Vector4d(o.x(), o.y(), l.w, l.h);
}

Eigen::Vector4d DrawLegend(Canvas* canvas, const std::vector<LegendEntry>& entries, Corner corner,
                           double font_px, const Eigen::Vector4d& region_px) {
  if (entries.empty()) return Eigen::Vector4d::Zero();
  const LegendLayout l = LayOutLegend(*canvas, entries, font_px);
  const double pad = l.pad, mark_w = l.mark_w, gap = l.gap, row_h = l.row_h, w = l.w, h = l.h;
  const Eigen::Vector2d o = BoxOrigin(*canvas, corner, w, h, region_px);
  canvas->FillRect(o.x(), o.y(), w, h, kPaper, 0.88);
  canvas->StrokeRect(o.x() + 0.5, o.y() + 0.5, w - 1, h - 1, kFrame, 1.0);
  for (size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double y = o.y() + pad + (i + 0.5) * row_h;
    const double x = o.x() + pad;
    if (e.mark == LegendEntry::Mark::kLine) {
      canvas->Polyline({{x, y}, {x + mark_w, y}}, e.rgb, std::max(e.size_px, 2.0));
    } else {
      // Three dots, as a scatter looks.
      const double r = std::max(0.5 * e.size_px, 2.5);
      for (double f : {0.2, 0.5, 0.8}) canvas->Disc({x + f * mark_w, y}, r, e.rgb);
    }
    canvas->Text(e.label, {x + mark_w + gap, y}, font_px, kInk, HAlign::kLeft, VAlign::kMiddle);
  }
  return Eigen::Vector4d(o.x(), o.y(), w, h);
}

double RoundDown125(double x) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(x)));
  double best = magnitude;
  for (double f : {2.0, 5.0, 10.0}) {
    if (f * magnitude <= x * (1 + 1e-9)) best = f * magnitude;
  }
  return best;
}

void DrawScaleBar(Canvas* canvas, double pixels_per_metre, double font_px, Corner corner,
                  double max_fraction) {
  const double length_m = RoundDown125(max_fraction * canvas->width() / pixels_per_metre);
  const double bar_px = length_m * pixels_per_metre;
  char label[32];
  if (length_m >= 1000) {
    std::snprintf(label, sizeof(label), "%g km", length_m / 1000);
  } else {
    std::snprintf(label, sizeof(label), "%g m", length_m);
  }
  const double pad = 0.6 * font_px, tick_h = 0.7 * font_px;
  const Eigen::Vector2d text = canvas->TextSize(label, font_px);
  const double w = pad + bar_px + pad + text.x() + pad;
  const double h = 2 * pad + std::max(text.y(), tick_h);
  const Eigen::Vector2d o = BoxOrigin(*canvas, corner, w, h);
  canvas->FillRect(o.x(), o.y(), w, h, kPaper, 0.85);
  const double y = o.y() + pad + 0.5 * std::max(text.y(), tick_h);
  const double x = o.x() + pad;
  canvas->FillRect(x, y - 0.15 * tick_h, bar_px, 0.3 * tick_h, kInk);
  canvas->FillRect(x, y - 0.5 * tick_h, 2, tick_h, kInk);
  canvas->FillRect(x + bar_px - 2, y - 0.5 * tick_h, 2, tick_h, kInk);
  canvas->Text(label, {x + bar_px + pad, y}, font_px, kInk, HAlign::kLeft, VAlign::kMiddle);
}

void DrawColourBar(Canvas* canvas, const std::function<Eigen::Vector3f(double)>& colour_of,
                   double lo, double hi, const std::string& label, double font_px) {
  const TickAxis axis = NiceAxis(lo, hi, 5);
  double label_w = 0;
  std::vector<std::string> texts;
  for (double t : axis.ticks) {
    if (t < lo - 1e-9 || t > hi + 1e-9) continue;  // ticks inside the ramp only
    texts.push_back(FormatTick(t, axis.step));
    label_w = std::max(label_w, canvas->TextSize(texts.back(), font_px).x());
  }
  const double pad = 0.6 * font_px, ramp_w = 1.2 * font_px;
  const double ramp_h = std::min(0.45 * canvas->height(), 14.0 * font_px);
  const double title_h = 1.6 * font_px;
  const double w =
      pad + std::max(ramp_w + 0.5 * pad + label_w, canvas->TextSize(label, font_px).x()) + pad;
  const double h = pad + title_h + ramp_h + pad + 0.5 * font_px;
  const Eigen::Vector2d o = BoxOrigin(*canvas, Corner::kTopRight, w, h);
  canvas->FillRect(o.x(), o.y(), w, h, kPaper, 0.88);
  canvas->Text(label, {o.x() + pad, o.y() + pad}, font_px, kInk, HAlign::kLeft, VAlign::kTop);
  const double top = o.y() + pad + title_h + 0.25 * font_px, x = o.x() + pad;
  for (int row = 0; row < static_cast<int>(ramp_h); ++row) {
    const double v = hi - (hi - lo) * (row + 0.5) / ramp_h;
    canvas->FillRect(x, top + row, ramp_w, 1.0, colour_of(v));
  }
  canvas->StrokeRect(x, top, ramp_w, ramp_h, kFrame, 1.0);
  size_t k = 0;
  for (double t : axis.ticks) {
    if (t < lo - 1e-9 || t > hi + 1e-9) continue;
    const double y = top + (hi - t) / (hi - lo) * ramp_h;
    canvas->FillRect(x + ramp_w, y - 0.5, 0.3 * pad, 1.0, kInk);
    canvas->Text(texts[k++], {x + ramp_w + 0.5 * pad, y}, font_px, kInk, HAlign::kLeft,
                 VAlign::kMiddle);
  }
}

FramedPicture FrameTopView(const RgbImage& picture, const TopViewMapping& m, double ground_z_m,
                           const std::string& title, double font_px, bool metre_axes) {
  const double f = font_px, tick = 0.4 * f;
  // World coordinate of a picture column / row on the ground plane.
  const double metres_per_px = 1.0 / m.PixelsPerMetre(ground_z_m);
  auto east = [&](double px) { return m.camera.x() + (px - 0.5 * m.width) * metres_per_px; };
  auto north = [&](double py) { return m.camera.y() - (py - 0.5 * m.height) * metres_per_px; };
  TickAxis x_axis, y_axis;
  double left = 0, bottom = 0, right = 0;
  const double top = title.empty() ? (metre_axes ? f : 0) : std::round(2.2 * f);
  Canvas measure(1, 1, kPaper);
  const double line_h = measure.TextSize("0", f).y();
  if (metre_axes) {
    // About one tick per 7 (x) and 5 (y) font sizes: labels never crowd.
    x_axis = NiceAxis(east(0), east(picture.width),
                      std::max(2, static_cast<int>(picture.width / (7 * f))));
    y_axis = NiceAxis(north(picture.height), north(0),
                      std::max(2, static_cast<int>(picture.height / (5 * f))));
    double label_w = 0;
    for (double t : y_axis.ticks) {
      label_w = std::max(label_w, measure.TextSize(TickLabel(y_axis, t), f).x());
    }
    left = std::round(0.6 * f + line_h + 0.6 * f + label_w + 0.4 * f + tick);
    bottom = std::round(tick + 0.3 * f + 2 * line_h + 1.2 * f);
    right = std::round(1.5 * f);
  }
  FramedPicture out;
  out.inner_origin_px = Eigen::Vector2d(left, top);
  out.image = RgbImage(picture.width + static_cast<int>(left + right),
                       picture.height + static_cast<int>(top + bottom), 255, 255, 255);
  for (int y = 0; y < picture.height; ++y) {
    std::copy_n(picture.at(0, y), 3 * static_cast<size_t>(picture.width),
                out.image.at(static_cast<int>(left), y + static_cast<int>(top)));
  }
  Canvas c(out.image);
  if (metre_axes) {
    const double x0 = left, y0 = top, w = picture.width, h = picture.height;
    for (double t : x_axis.ticks) {
      const double x = x0 + std::round((t - east(0)) / metres_per_px) + 0.5;
      if (x < x0 || x > x0 + w) continue;
      c.Polyline({{x, y0 + h}, {x, y0 + h + tick}}, kInk, 1.0);
      c.Text(TickLabel(x_axis, t), {x, y0 + h + tick + 0.3 * f}, f, kInk, HAlign::kCenter,
             VAlign::kTop);
    }
    for (double t : y_axis.ticks) {
      const double y = y0 + std::round((north(0) - t) / metres_per_px) + 0.5;
      if (y < y0 || y > y0 + h) continue;
      c.Polyline({{x0 - tick, y}, {x0, y}}, kInk, 1.0);
      c.Text(TickLabel(y_axis, t), {x0 - tick - 0.4 * f, y}, f, kInk, HAlign::kRight,
             VAlign::kMiddle);
    }
    c.StrokeRect(x0 - 0.5, y0 - 0.5, w + 1, h + 1, kInk, 1.0);
    c.Text("east [m]", {x0 + 0.5 * w, y0 + h + bottom - 0.6 * f}, f, kInk, HAlign::kCenter,
           VAlign::kBottom);
    c.Text("north [m]", {0.6 * f, y0 + 0.5 * h}, f, kInk, HAlign::kCenter, VAlign::kTop, false,
           90.0);
  }
  if (!title.empty()) {
    c.Text(title, {0.5 * c.width(), 0.5 * top}, 1.1 * f, kInk, HAlign::kCenter, VAlign::kMiddle,
           true);
  }
  out.image = c.ToImage();
  return out;
}

}  // namespace galio
