// report.md of a sweep with its figures: each metric against each free axis, the median over
// the seeds as a line and the p10-p90 band as two thin lines, one colour per scene.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sweep/sweep_results.h"

namespace galio {

// Writes OUT/report.md and OUT/figures/METRIC-vs-AXIS.png. Throws std::runtime_error when a
// file cannot be written.
void WriteSweepReport(const std::string& out_dir, const SweepSpec& spec,
                      const std::vector<SweepRun>& runs,
                      const std::map<std::string, RunResult>& results);

}  // namespace galio
