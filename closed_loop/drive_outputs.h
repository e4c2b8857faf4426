// The files a closed-loop drive writes besides the pipeline's: controller.csv (what the
// controller got, against the truth), drive.json (the drive's measures), and the `closed_loop`
// section of its recording's meta.yaml. Formats: docs/formats.md, "A closed-loop drive".
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <string>

#include "closed_loop/closed_loop_config.h"
#include "closed_loop/closed_loop_run.h"
#include "closed_loop/localization_output.h"

namespace galio {

class ControllerLog {
 public:
  // Throws std::runtime_error when the file cannot be created.
  explicit ControllerLog(const std::string& path);
  ~ControllerLog();
  ControllerLog(const ControllerLog&) = delete;
  ControllerLog& operator=(const ControllerLog&) = delete;

  // One request of the controller at t: the output it got (for time s.t), that output as
  // steered on (any test offset added), the truth at s.t, and the truth at t, all in the route
  // frame.
  void Add(double t, const LocalizationSample& s, const Eigen::Isometry3d& T_route_est,
           const Eigen::Isometry3d& T_route_true, const Eigen::Isometry3d& T_route_true_now,
           bool stopped);
  // Throws std::runtime_error when the file was not written completely.
  void Close();

  // The output's horizontal error against the truth at its own time [m].
  double mean_error_m() const { return rows_ > 0 ? sum_error_m_ / rows_ : 0.0; }
  double max_error_m() const { return max_error_m_; }
  double last_error_m() const { return last_error_m_; }

 private:
  std::string path_;
  FILE* file_ = nullptr;
  int rows_ = 0;
  double sum_error_m_ = 0, max_error_m_ = 0, last_error_m_ = 0;
};

YAML::Node ClosedLoopMetaSection(const ClosedLoopConfig& config);

// Throws std::runtime_error when it cannot be written.
void WriteDriveJson(const std::string& path, const DriveRequest& request,
                    const DriveSummary& summary);

}  // namespace galio
