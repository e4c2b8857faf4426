// `galio drive`: a closed-loop drive, the car steering on galio's estimate
// (closed_loop/closed_loop_run.h): a scenario file, a whole suite of them, or a scene.
#pragma once

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace galio {

// A scenario ran but missed a criterion: `galio` exits 3.
class CriteriaFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void AddDriveCommand(CLI::App* app);

}  // namespace galio
