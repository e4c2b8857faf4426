// status.csv: one row per revolution of a run (docs/formats.md). The columns, their formats
// and their order are one table in status_table.cc, from which the header and every row are
// written, so they cannot drift apart.
#pragma once

#include <string>

#include "estimator/estimator.h"

namespace galio {

// What one row of status.csv is written from.
struct StatusRow {
  const ScanEstimate& e;
  double gps_ms, loop_ms, map_ms;  // [ms] the pipeline's stages after the estimator
  bool gps_aligned;
  const char* loop;   // the loop closer's outcome at the revolution, "off" without
  std::string solve;  // RunPipeline::SolveOutcome
};

// The header line and one row's line, each ending in a newline.
std::string StatusHeader();
std::string StatusLine(const StatusRow& row);

}  // namespace galio
