// The figures of `galio run`: the trajectories over the scene seen from above
// (trajectories.png), the built map (map.png) and the position error over time
// (position_error.png). Pictures are for people: one that cannot be drawn is a warning, not a
// failed run.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "apps/run_evaluation.h"
#include "report/report_writer.h"
#include "sim/renderer.h"

namespace galio {

// The scene seen from above, under trajectories.png. It needs neither the estimates nor the
// truth, so `galio run` renders it on a core an estimator has finished with.
struct SceneView {
  std::optional<TopView> view;  // nullopt when it could not be rendered
  std::string error;            // then: why
};
// Never throws: a scene that cannot be loaded or rendered is an error in the result.
SceneView RenderSceneView(const std::string& scene, uint64_t seed);
SceneView RenderSceneView(const Scene& scene);

struct RunFigureInput {
  std::string scene;  // for the top view: scene name or YAML path, with its seed
  uint64_t seed = 0;
  const Trajectory* truth = nullptr;  // IMU poses in ENU
  const RunEvaluation* evaluation = nullptr;
  std::string map_pcd;  // the full system's map; no map figure when the file is missing
  std::string out_dir;  // where the PNGs go
  // Rendered ahead by RenderSceneView(scene, seed); null: WriteRunFigures renders it.
  const SceneView* scene_view = nullptr;
};

struct RunFigures {
  std::vector<ReportFigure> written;  // relative to out_dir
  std::vector<std::string> warnings;  // one per figure not drawn, or drawn without the scene
};

RunFigures WriteRunFigures(const RunFigureInput& input);

}  // namespace galio
