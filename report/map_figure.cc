#include "report/map_figure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace galio {
namespace {

// Low and high percentile of the heights, from at most ~200k of them (evenly strided).
std::pair<double, double> HeightRange(const std::vector<Eigen::Vector3f>& points) {
  const size_t stride = std::max<size_t>(1, points.size() / 200000);
  std::vector<float> z;
  for (size_t i = 0; i < points.size(); i += stride) {
    if (std::isfinite(points[i].z())) z.push_back(points[i].z());
  }
  if (z.empty()) return {0.0, 1.0};
  const size_t lo = z.size() / 100, hi = z.size() - 1 - z.size() / 100;
  std::nth_element(z.begin(), z.begin() + static_cast<long>(lo), z.end());
  const double z_lo = z[lo];
  std::nth_element(z.begin(), z.begin() + static_cast<long>(hi), z.end());
  const double z_hi = z[hi];
  return {z_lo, z_hi > z_lo + 0.1 ? z_hi : z_lo + 0.1};
}

TopViewMapping FitToPoints(const std::vector<Eigen::Vector3f>& points,
                           const MapFigureOptions& options) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p.head<2>().cast<double>());
    hi = hi.cwiseMax(p.head<2>().cast<double>());
  }
  if (!lo.allFinite()) throw std::invalid_argument("map figure: no finite map point");
  return FitTopViewMapping(lo, hi, options.width_px, options.height_px, options.margin_m);
}

}  // namespace

Eigen::Vector3f HeightColour(double z_m, double lo_m, double hi_m) {
  static const float kStops[5][3] = {{0.18f, 0.25f, 0.85f},
                                     {0.05f, 0.75f, 0.90f},
                                     {0.30f, 0.85f, 0.30f},
                                     {0.98f, 0.88f, 0.20f},
                                     {0.90f, 0.20f, 0.12f}};
  const double t = 4.0 * std::clamp((z_m - lo_m) / std::max(hi_m - lo_m, 1e-9), 0.0, 1.0);
  const int i = std::min(3, static_cast<int>(t));
  const float f = static_cast<float>(t - i);
  Eigen::Vector3f c;
  for (int k = 0; k < 3; ++k) c[k] = (1 - f) * kStops[i][k] + f * kStops[i + 1][k];
  return c;
}

MapFigure RenderMapFigure(const std::vector<Eigen::Vector3f>& points_world,
                          const std::vector<TrackLayer>& tracks, const MapFigureOptions& options,
                          const TopViewMapping* mapping) {
  if (options.point_size_px < 1 || options.point_size_px > 32) {
    throw std::invalid_argument("map figure: point size must be 1..32 px");
  }
  if (!mapping && points_world.empty()) {
    throw std::invalid_argument("map figure: no map points and no mapping to show");
  }
  MapFigure figure;
  figure.mapping = mapping ? *mapping : FitToPoints(points_world, options);
  const int w = figure.mapping.width, h = figure.mapping.height;
  if (w < 16 || h < 16 || w > 16384 || h > 16384) {
    throw std::invalid_argument("map figure size must be 16..16384 pixels per side");
  }
  const auto range = HeightRange(points_world);
  figure.z_min_m = options.z_min_m.value_or(range.first);
  figure.z_max_m = options.z_max_m.value_or(range.second);
  if (!(figure.z_max_m > figure.z_min_m)) {
    throw std::invalid_argument("map figure: z_max_m must be above z_min_m");
  }

  // Highest point per pixel; a square of point_size_px around where the point lands.
  std::vector<float> top(static_cast<size_t>(w) * h, -std::numeric_limits<float>::infinity());
  const int r0 = (options.point_size_px - 1) / 2, r1 = options.point_size_px / 2;
  for (const Eigen::Vector3f& p : points_world) {
    if (!p.allFinite()) continue;
    const Eigen::Vector2d px = figure.mapping.Pixel(p.cast<double>());
    const int cx = static_cast<int>(std::floor(px.x())), cy = static_cast<int>(std::floor(px.y()));
    if (cx + r1 < 0 || cy + r1 < 0 || cx - r0 >= w || cy - r0 >= h) continue;
    for (int y = std::max(0, cy - r0); y <= std::min(h - 1, cy + r1); ++y) {
      for (int x = std::max(0, cx - r0); x <= std::min(w - 1, cx + r1); ++x) {
        float& z = top[static_cast<size_t>(y) * w + x];
        z = std::max(z, p.z());
      }
    }
  }
  RgbImage image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float z = top[static_cast<size_t>(y) * w + x];
      const Eigen::Vector3f c =
          std::isfinite(z) ? HeightColour(z, figure.z_min_m, figure.z_max_m) : options.background;
      uint8_t* out = image.at(x, y);
      for (int k = 0; k < 3; ++k) {
        out[k] = static_cast<uint8_t>(std::lround(255.0f * std::clamp(c[k], 0.0f, 1.0f)));
      }
    }
  }

  Canvas canvas(image);
  DrawTracks(&canvas, figure.mapping, tracks);
  DrawLegend(&canvas, LegendOf(tracks), options.legend_corner, options.font_px);
  if (options.colour_bar) {
    const double lo = figure.z_min_m, hi = figure.z_max_m;
    DrawColourBar(
        &canvas, [lo, hi](double z) { return HeightColour(z, lo, hi); }, lo, hi, "height [m]",
        options.font_px);
  }
  if (options.scale_bar) {
    DrawScaleBar(&canvas, figure.mapping.PixelsPerMetre(0.5 * (figure.z_min_m + figure.z_max_m)),
                 options.font_px);  // the ground under the points' middle height
  }
  const double ground_z = 0.5 * (figure.z_min_m + figure.z_max_m);
  FramedPicture framed = FrameTopView(canvas.ToImage(), figure.mapping, ground_z, options.title,
                                      options.font_px, options.metre_axes);
  figure.image = std::move(framed.image);
  figure.inner_origin_px = framed.inner_origin_px;
  return figure;
}

}  // namespace galio
