// The figures of `galio run`: the trajectories over the scene seen from above
// (trajectories.png), the built map (map.png) and the position error over time
// (position_error.png). Pictures are for people: one that cannot be drawn is a warning, not a
// failed run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "apps/run_evaluation.h"
#include "report/report_writer.h"

namespace galio {

struct RunFigureInput {
  std::string scene;  // for the top view: scene name or YAML path, with its seed
  uint64_t seed = 0;
  const Trajectory* truth = nullptr;  // IMU poses in ENU
  const RunEvaluation* evaluation = nullptr;
  std::string map_pcd;  // the full system's map; no map figure when the file is missing
  std::string out_dir;  // where the PNGs go
};

struct RunFigures {
  std::vector<ReportFigure> written;  // relative to out_dir
  std::vector<std::string> warnings;  // one per figure not drawn, or drawn without the scene
};

RunFigures WriteRunFigures(const RunFigureInput& input);

}  // namespace galio
