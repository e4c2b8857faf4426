// RunPipeline's files at the end of a run: gps.csv, origin.yaml, trajectory_wgs84.csv and
// loops.csv of a GPS run, map.pcd, the saved map (RUN/map/) or, with --extend, the map with
// the run added (run_pipeline.h).
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <utility>

#include "apps/run_pipeline.h"
#include "common/stop_request.h"
#include "drivers/files/file_output.h"
#include "drivers/files/map_io.h"
#include "maps/map_store.h"

namespace galio {

// gps.csv (every usable fix, its verdict), origin.yaml, trajectory_wgs84.csv.
void RunPipeline::WriteGpsOutputs(const Trajectory& final_poses) const {
  std::string csv = "t,east,north,up,sigma_h,sigma_v,verdict,chi2\n";
  char line[256];
  for (const FixRecord& f : graph_.fixes()) {
    const GpsMeasurement& m = f.measurement;
    std::snprintf(line, sizeof line, "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%s,%.3f\n", m.t, m.p_enu.x(),
                  m.p_enu.y(), m.p_enu.z(), m.sigma_m.x(), m.sigma_m.z(), FixVerdictName(f.verdict),
                  f.chi2);
    csv += line;
  }
  WriteTextOrThrow(run_.Path("gps.csv"), csv);
  if (!origin_) return;  // no fix ever came (a silent receiver)
  WriteOriginYaml(run_.Path(kMapOriginFile), origin_->latitude, origin_->longitude,
                  origin_->altitude);
  if (!graph_.aligned()) return;
  std::string wgs = "t,latitude,longitude,height\n";
  for (const StampedPose& p : final_poses) {
    const Eigen::Vector3d g = enu_->ToGeodetic(p.T_world_body.translation());
    std::snprintf(line, sizeof line, "%.6f,%.9f,%.9f,%.4f\n", p.t, g.x(), g.y(), g.z());
    wgs += line;
  }
  WriteTextOrThrow(run_.Path("trajectory_wgs84.csv"), wgs);
  // loops.csv: every accepted loop closure, the relative pose it measured (IMU at t_a to IMU
  // at t_b, in t_a's frame) and how far it moved the guess.
  std::string loops = "t_a,t_b,x,y,z,qx,qy,qz,qw,correction_m\n";
  for (const LoopConstraint& c : graph_.Loops()) {
    const Eigen::Quaterniond q(c.T_a_b.rotation());
    const Eigen::Vector3d& p = c.T_a_b.translation();
    std::snprintf(line, sizeof line, "%.6f,%.6f,%.4f,%.4f,%.4f,%.7f,%.7f,%.7f,%.7f,%.4f\n", c.t_a,
                  c.t_b, p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w(), c.correction_m);
    loops += line;
  }
  WriteTextOrThrow(run_.Path("loops.csv"), loops);
}

void RunPipeline::WriteMap(const Trajectory& poses) {
  size_t k = 0;
  const auto pose_at = [&](double t) -> std::optional<Eigen::Isometry3d> {
    while (k < poses.size() && poses[k].t < t - 1e-6) ++k;
    if (k < poses.size() && std::abs(poses[k].t - t) < 1e-6) return poses[k].T_world_body;
    return std::nullopt;
  };
  // The map of a long drive takes seconds (14 s on the industrial route): a stop request of a
  // batch run ends it between two scans.
  MapCloud map = map_->Finish().Build(pose_at, nullptr, ThrowIfStopRequested);
  WriteMapPcd(run_.Path("map.pcd"), map);
  if (in_map_ && session_map_) {
    ExtendMap(poses, std::move(map));
  } else if (session_map_) {
    WriteSessionMap(poses, std::move(map));
  }
}

Trajectory RunPipeline::FinishInMap(PipelineSummary* summary) {
  Trajectory poses = in_map_->Finish();
  summary->map = in_map_->summary();
  if (options_.extend && poses.empty()) {
    throw std::runtime_error("--extend: the vehicle was never found in the map " +
                             options_.map_dir + ", so nothing can be added to it");
  }
  if (!poses.empty()) return poses;
  std::fprintf(stderr,
               "%s: warning: the vehicle was never found in the map %s; trajectory.tum is in "
               "the odometry frame\n",
               options_.name.c_str(), options_.map_dir.c_str());
  return odometry_;
}

void RunPipeline::ExtendMap(const Trajectory& poses, MapCloud dense) {
  SessionMapInput meta{poses};
  meta.gnss_lever_arm_m = gnss_lever_arm_m_;
  meta.dataset = options_.dataset;
  meta.start_time_utc = options_.start_time_utc;
  meta.galio_version = options_.galio_version.empty() ? "unknown" : options_.galio_version;
  extended_map_ = std::make_shared<SessionMap>(in_map_->map());
  extension_ = in_map_->Extend(*session_map_, meta, std::move(dense), config_.map_extension,
                               extended_map_.get());
}

void RunPipeline::WriteSessionMap(const Trajectory& poses, MapCloud dense) const {
  SessionMapInput in{poses};
  in.georeferenced = options_.use_gps && graph_.aligned() && origin_.has_value();
  if (origin_) {
    in.latitude_deg = origin_->latitude;
    in.longitude_deg = origin_->longitude;
    in.altitude_m = origin_->altitude;
  }
  if (options_.use_gps) {
    in.loops = graph_.Loops();
    in.fixes = &graph_.fixes();
  }
  in.dataset = options_.dataset;
  in.start_time_utc = options_.start_time_utc;
  in.galio_version = options_.galio_version.empty() ? "unknown" : options_.galio_version;
  in.gnss_lever_arm_m = gnss_lever_arm_m_;
  SessionMap map = session_map_->Build(in, std::move(dense));
  // One session: the georeference is its fixes', as uncertain as its receiver's common offset.
  EstimateGeoreference(config_.map_extension.georeference, &map);
  galio::WriteSessionMap(run_.Path("map"), map);
}

}  // namespace galio
