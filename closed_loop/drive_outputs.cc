#include "closed_loop/drive_outputs.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/units.h"
#include "report/json_text.h"

namespace galio {
namespace {

double YawDeg(const Eigen::Isometry3d& T) { return RadToDeg(YawOf(T)); }

const char* PoseName(SteeringPose p) {
  switch (p) {
    case SteeringPose::kOnline:
      return "online";
    case SteeringPose::kOdometry:
      return "odometry";
    case SteeringPose::kTruth:
      return "truth";
  }
  return "?";
}

}  // namespace

ControllerLog::ControllerLog(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot create '" + path + "'");
  std::fputs(
      "t,t_pose,est_x,est_y,est_yaw_deg,true_x,true_y,true_yaw_deg,error_m,true_now_x,"
      "true_now_y,age_s,status,gps_aligned,stopped\n",
      file_);
}

ControllerLog::~ControllerLog() {
  if (file_) std::fclose(file_);
}

void ControllerLog::Add(double t, const LocalizationSample& s, const Eigen::Isometry3d& T_route_est,
                        const Eigen::Isometry3d& T_route_true,
                        const Eigen::Isometry3d& T_route_true_now, bool stopped) {
  const Eigen::Vector3d e = T_route_est.translation(), g = T_route_true.translation();
  const double error = (e - g).head<2>().norm();
  ++rows_;
  sum_error_m_ += error;
  max_error_m_ = std::max(max_error_m_, error);
  last_error_m_ = error;
  const Eigen::Vector3d n = T_route_true_now.translation();
  std::fprintf(file_, "%.3f,%.4f,%.4f,%.4f,%.3f,%.4f,%.4f,%.3f,%.4f,%.4f,%.4f,%.3f,%s,%d,%d\n", t,
               s.t, e.x(), e.y(), YawDeg(T_route_est), g.x(), g.y(), YawDeg(T_route_true), error,
               n.x(), n.y(), s.age_s, EstimatorStatusName(s.status), s.gps_aligned ? 1 : 0,
               stopped ? 1 : 0);
}

void ControllerLog::Close() {
  const bool ok = std::ferror(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) throw std::runtime_error("write failed for '" + path_ + "'");
}

YAML::Node ClosedLoopMetaSection(const ClosedLoopConfig& c) {
  YAML::Node n;
  n["closed_loop"]["pose"] = PoseName(c.pose);
  n["closed_loop"]["processing_s"] = c.processing_s;
  n["closed_loop"]["latency_s"] = c.latency_s;
  return n;
}

void WriteDriveJson(const std::string& path, const DriveRequest& r, const DriveSummary& s) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot create '" + path + "'");
  const ClosedLoopConfig& c = r.config.closed_loop;
  std::fprintf(f, "{\n  \"scene\": %s,\n  \"seed\": %llu,\n", JsonString(r.scene).c_str(),
               static_cast<unsigned long long>(r.seed));
  std::fprintf(f, "  \"pose\": \"%s\",\n  \"latency_s\": %.4f,\n  \"processing_s\": %.4f,\n",
               PoseName(c.pose), c.latency_s, c.processing_s);
  std::fprintf(f, "  \"simulated_s\": %.3f,\n  \"wall_s\": %.3f,\n  \"real_time_factor\": %.2f,\n",
               s.simulated_s, s.wall_s, s.wall_s > 0 ? s.simulated_s / s.wall_s : 0.0);
  std::fprintf(f, "  \"completed\": %s,\n  \"ended_because\": %s,\n",
               s.completed ? "true" : "false", JsonString(s.ended_because).c_str());
  std::fprintf(f, "  \"safe_stop\": %s,\n  \"safe_stop_t\": %.3f,\n  \"safe_stop_reason\": %s,\n",
               s.safe_stop ? "true" : "false", s.safe_stop_t,
               JsonString(s.safe_stop_reason).c_str());
  std::fprintf(f,
               "  \"cross_track_mean_m\": %.4f,\n  \"cross_track_max_m\": %.4f,\n"
               "  \"route_fraction\": %.4f,\n",
               s.cross_track_mean_m, s.cross_track_max_m, s.route_fraction);
  std::fprintf(f, "  \"localization_mean_m\": %.4f,\n  \"localization_max_m\": %.4f,\n",
               s.localization_mean_m, s.localization_max_m);
  std::fprintf(f,
               "  \"ape_enu_mean_m\": %s,\n  \"ape_enu_max_m\": %s,\n  \"ape_se3_mean_m\": %s,\n"
               "  \"ape_se3_max_m\": %s,\n  \"rpe_100m_pct\": %s,\n",
               JsonNumber(s.ape_enu_mean_m).c_str(), JsonNumber(s.ape_enu_max_m).c_str(),
               JsonNumber(s.ape_se3_mean_m).c_str(), JsonNumber(s.ape_se3_max_m).c_str(),
               JsonNumber(s.rpe_100m_pct).c_str());
  std::fprintf(f,
               "  \"clearance_min_m\": %.3f,\n  \"closest_obstacle\": %s,\n  \"clearance_t\": "
               "%.2f,\n  \"collision\": %s,\n",
               s.clearance_min_m, JsonString(s.closest_obstacle).c_str(), s.clearance_t,
               s.collision ? "true" : "false");
  std::fprintf(f,
               "  \"revolutions\": %d,\n  \"skipped_revolutions\": %d,\n  \"median_ms\": %.2f,\n"
               "  \"p99_ms\": %.2f,\n  \"gps_aligned\": %s,\n  \"gps_fixes\": %d,\n"
               "  \"gps_used\": %d,\n  \"gps_rejected\": %d,\n",
               s.revolutions, s.skipped_revolutions, s.median_ms, s.p99_ms,
               s.gps_aligned ? "true" : "false", s.gps_fixes, s.gps_used, s.gps_rejected);
  std::fprintf(f, "  \"gps_cep_m\": %s,\n  \"gps_p95_m\": %s,\n  \"gps_nlos_pct\": %s\n}\n",
               JsonNumber(s.gps_error.cep_m).c_str(), JsonNumber(s.gps_error.p95_m).c_str(),
               JsonNumber(s.gps_nlos_pct).c_str());
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("write failed for '" + path + "'");
}

}  // namespace galio
