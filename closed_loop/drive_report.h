// report.md of a closed-loop drive, with its figures: paths.png (the path the car was to drive,
// the true path and galio's estimate as the controller got it, the faults marked on the true
// path) and errors.png (the true cross-track error and the localisation error over time, the
// faults marked as bars). Plain background: the drive's figures must not need OpenGL.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "closed_loop/closed_loop_run.h"
#include "closed_loop/verdict.h"

namespace galio {

// What the drive recorded for its figures, in the world frame.
struct DriveTraces {
  std::vector<Eigen::Vector3d> route;            // the follower's path, every metre
  std::vector<double> t_truth;                   // [s]
  std::vector<Eigen::Vector3d> truth, estimate;  // true body, and the controller's pose
  std::vector<double> t_track, cross_track_m;    // while driving
  std::vector<double> t_localization, localization_m;
};

// Writes dir/report.md, dir/paths.png and dir/errors.png. `scenario` and `criteria` may be
// null (a drive without a scenario). Throws std::runtime_error when a file cannot be written.
void WriteDriveReport(const std::string& dir, const DriveRequest& request,
                      const DriveSummary& summary, const DriveTraces& traces,
                      const std::vector<Criterion>* criteria);

}  // namespace galio
