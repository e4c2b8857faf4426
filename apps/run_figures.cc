#include "apps/run_figures.h"

#include <filesystem>
#include <limits>

#include "drivers/files/map_io.h"
#include "report/line_plot.h"
#include "report/map_figure.h"
#include "report/trajectory_figure.h"
#include "sim/renderer.h"
#include "sim/scene.h"

namespace galio {
namespace {

const Eigen::Vector3f kTruthRgb(0.05f, 0.05f, 0.05f);
const Eigen::Vector3f kOursRgb(0.90f, 0.10f, 0.10f);
const Eigen::Vector3f kLidarInertialRgb(0.15f, 0.40f, 0.95f);
const Eigen::Vector3f kGpsRgb(1.00f, 0.60f, 0.00f);

std::vector<Eigen::Vector3d> Positions(const Trajectory& trajectory) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(trajectory.size());
  for (const StampedPose& s : trajectory) p.push_back(s.T_world_body.translation());
  return p;
}

// The scene from above (MuJoCo, EGL), or a plain grey picture over the trajectories' extent
// when the scene cannot be loaded or rendered.
struct Background {
  RgbImage image;
  TopViewMapping mapping;
};

Background TopViewOrPlain(const RunFigureInput& in, RunFigures* out) {
  const SceneView rendered = in.scene_view ? SceneView() : RenderSceneView(in.scene, in.seed);
  const SceneView& scene = in.scene_view ? *in.scene_view : rendered;
  if (scene.view) return {scene.view->image, scene.view->mapping};
  out->warnings.push_back("trajectories.png drawn without the scene: " + scene.error);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  const RunEvaluation& ev = *in.evaluation;
  for (const Trajectory* t :
       {in.truth, &ev.ours.in_enu, &ev.lidar_inertial.in_enu, &ev.gps.in_enu}) {
    for (const StampedPose& p : *t) {
      lo = lo.cwiseMin(p.T_world_body.translation().head<2>());
      hi = hi.cwiseMax(p.T_world_body.translation().head<2>());
    }
  }
  Background b;
  b.mapping = FitTopViewMapping(lo, hi, 1600, 1200, 20.0);
  b.image = RgbImage(b.mapping.width, b.mapping.height, 235, 235, 235);
  return b;
}

std::vector<TrackLayer> Tracks(const RunFigureInput& in) {
  const RunEvaluation& ev = *in.evaluation;
  std::vector<TrackLayer> layers;
  TrackLayer gps{
      "raw GPS fixes", Positions(ev.gps.in_enu), kGpsRgb, TrackLayer::Style::kDots, 7.0, 0.9, true};
  TrackLayer truth{
      "ground truth", Positions(*in.truth), kTruthRgb, TrackLayer::Style::kLine, 5.0, 1.0, true};
  TrackLayer li{std::string(kLidarInertialName) + " (from the start pose)",
                Positions(ev.lidar_inertial.in_enu),
                kLidarInertialRgb,
                TrackLayer::Style::kLine,
                3.0,
                1.0,
                true};
  TrackLayer ours{
      kOursName, Positions(ev.ours.in_enu), kOursRgb, TrackLayer::Style::kLine, 3.0, 1.0, true};
  for (TrackLayer* l : {&gps, &truth, &li, &ours}) {
    if (!l->points_world.empty()) layers.push_back(*l);
  }
  return layers;
}

void PositionErrorPlot(const RunEvaluation& ev, const std::string& path) {
  std::vector<PlotSeries> series;
  const struct {
    const MethodEvaluation* m;
    Eigen::Vector3f rgb;
    PlotSeries::Style style;
    double width;
  } rows[] = {{&ev.gps, kGpsRgb, PlotSeries::Style::kMarkers, 6.0},
              {&ev.lidar_inertial, kLidarInertialRgb, PlotSeries::Style::kLine, 2.5},
              {&ev.ours, kOursRgb, PlotSeries::Style::kLine, 2.5}};
  for (const auto& row : rows) {
    if (row.m->enu.t.empty()) continue;
    series.push_back({row.m->name, row.m->enu.t, row.m->enu.position_error_series_m, row.rgb,
                      row.style, row.width});
  }
  LinePlotOptions options;
  options.title = "position error in ENU (LiDAR-inertial started from the true start pose)";
  options.x_label = "time [s]";
  options.y_label = "position error [m]";
  options.y_log = true;  // raw GPS metres against odometry centimetres
  LinePlot(std::move(series), options).WritePng(path);
}

}  // namespace

SceneView RenderSceneView(const Scene& scene) {
  SceneView out;
  try {
    TopViewOptions options;
    options.scale_bar = false;  // the figure draws its own
    out.view = RenderTopView(scene, {}, options);
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

SceneView RenderSceneView(const std::string& scene, uint64_t seed) {
  try {
    return RenderSceneView(LoadScene(scene, seed));
  } catch (const std::exception& e) {
    SceneView out;
    out.error = e.what();
    return out;
  }
}

RunFigures WriteRunFigures(const RunFigureInput& in) {
  namespace fs = std::filesystem;
  RunFigures out;
  const std::string dir = in.out_dir + "/";
  const std::vector<TrackLayer> layers = Tracks(in);
  Background background;
  try {
    background = TopViewOrPlain(in, &out);
    TrajectoryFigureOptions options;
    options.title = in.scene + ", seed " + std::to_string(in.seed) + ": trajectories in ENU";
    WritePng(dir + "trajectories.png",
             RenderTrajectoryFigure(background.image, background.mapping, layers, options).image);
    out.written.push_back({"trajectories.png", "trajectories over the scene (ENU)"});
  } catch (const std::exception& e) {
    out.warnings.push_back(std::string("trajectories.png not drawn: ") + e.what());
  }

  std::error_code ec;
  if (!fs::is_regular_file(in.map_pcd, ec)) {
    out.warnings.push_back("map.png not drawn: no map at '" + in.map_pcd + "'");
  } else {
    try {
      const MapCloud map = ReadMapPcd(in.map_pcd);
      std::vector<Eigen::Vector3f> points;
      points.reserve(map.points.size());
      for (const MapPoint& p : map.points) points.emplace_back(p.x, p.y, p.z);
      MapFigureOptions options;
      options.title = "map of " + std::string(kOursName) + ", coloured by height";
      const bool have_mapping = background.mapping.width > 0;
      std::vector<TrackLayer> tracks;
      for (const TrackLayer& l : layers) {
        if (l.label == kOursName) tracks.push_back(l);
      }
      WritePng(dir + "map.png", RenderMapFigure(points, tracks, options,
                                                have_mapping ? &background.mapping : nullptr)
                                    .image);
      out.written.push_back({"map.png", "the map built by the full system, seen from above"});
    } catch (const std::exception& e) {
      out.warnings.push_back(std::string("map.png not drawn: ") + e.what());
    }
  }

  try {
    PositionErrorPlot(*in.evaluation, dir + "position_error.png");
    out.written.push_back({"position_error.png", "position error over time (ENU)"});
  } catch (const std::exception& e) {
    out.warnings.push_back(std::string("position_error.png not drawn: ") + e.what());
  }
  return out;
}

}  // namespace galio
