// A scenario's verdict: each pass criterion it states (scenario.h), the value measured, and
// whether it was met; written as verdict.json (docs/formats.md, "A closed-loop drive").
#pragma once

#include <string>
#include <vector>

#include "closed_loop/closed_loop_run.h"
#include "closed_loop/scenario.h"

namespace galio {

struct Criterion {
  std::string name;      // the scenario's key, e.g. "cross_track_max_m"
  std::string expected;  // e.g. "<= 0.5", "true"
  std::string measured;  // e.g. "0.214", "false"
  bool pass = false;
};

std::vector<Criterion> Judge(const PassCriteria& pass, const DriveSummary& summary);
bool AllPass(const std::vector<Criterion>& criteria);

// Throws std::runtime_error when it cannot be written.
void WriteVerdictJson(const std::string& path, const Scenario& scenario,
                      const DriveSummary& summary, const std::vector<Criterion>& criteria);

}  // namespace galio
