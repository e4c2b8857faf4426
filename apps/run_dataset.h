// The dataset of `galio run`: simulated into the run's folder, carried over from the run being
// replaced when it was made from the same request, or a given one read where it is.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "sim/scene.h"
#include "sim/simulation.h"

namespace galio {

struct RunDatasetRequest {
  std::string scene = "industrial";  // scene name or YAML path
  uint64_t seed = 1;
  double duration_s = 0;  // [s] 0: the whole route
  SimConfig sim;
  std::string given;    // --dataset: read where it is (a copy when it lies inside run_dir)
  std::string run_dir;  // the run's target folder (DIR); its dataset/ may be reused
  std::string staged;   // where a simulated or carried-over dataset goes (staging/dataset)
};

// A simulated dataset comes without its pictures (scene_top.png, lidar_scan.png): rendering
// them on the CPU takes seconds, which `galio run` spends on its second core while the
// estimator runs (RenderDatasetPicturesOf) instead of before it.
struct RunDataset {
  enum class Source { kSimulated, kReused, kGiven };
  Source source = Source::kSimulated;
  std::string dir;  // the folder to read
  // From its meta.yaml.
  std::string scene;
  uint64_t seed = 0;
  double duration_s = 0;                        // [s]
  std::optional<SimulationSummary> simulation;  // when simulated here
  double wall_s = 0;                            // [s] simulating or copying
};

// Throws ConfigError for a given folder that is not a dataset, and what RunSimulation throws.
RunDataset PrepareRunDataset(const RunDatasetRequest& request);

// The pictures `galio simulate` draws, into the dataset folder `dir` of the scene: the view
// from above with the route and the driven truth, and the revolution a third into the drive.
// Returns what went wrong ("" when both were written); never throws (pictures are for people).
std::string RenderDatasetPicturesOf(const std::string& dir, const Scene& scene);

// DIR/run.yaml: the request a run was made from, so that a later run can tell whether the
// dataset in DIR is the one it would simulate.
inline constexpr const char* kRunRecordFile = "run.yaml";
void WriteRunRecord(const std::string& path, const RunDatasetRequest& request);

}  // namespace galio
