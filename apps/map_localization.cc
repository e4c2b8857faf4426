#include "apps/map_localization.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "apps/input_boundary.h"
#include "common/local_enu.h"
#include "common/stopwatch.h"
#include "drivers/files/file_output.h"
#include "drivers/files/map_io.h"
#include "drivers/files/tum_io.h"
#include "maps/map_store.h"

namespace galio {

std::shared_ptr<const SessionMap> ReadMapForRun(const std::string& dir) {
  if (dir.empty()) return nullptr;
  auto map = std::make_shared<SessionMap>(ReadSessionMap(dir));
  if (map->keyframes.empty()) throw InputError("map '" + dir + "': no keyframes");
  return map;
}

MapLocalization::MapLocalization(std::shared_ptr<const SessionMap> map, const std::string& map_dir,
                                 const EstimatorConfig& config, const StagedDirectory& run,
                                 EventLog* events)
    : map_(std::move(map)),
      map_dir_(map_dir),
      run_(run),
      events_(events),
      tracker_(map_->keyframes, config.map_tracking, config.relocalization),
      lost_after_(config.map_tracking.lost_after) {
  summary_.map_points = tracker_.map_points();
  csv_ = OpenOrThrow(run.Path("map_tracking.csv"), "w");
  std::fputs("t,state,attempt,registered,match_fraction,x,y,z,qx,qy,qz,qw,ms\n", csv_);
}

MapLocalization::~MapLocalization() {
  if (csv_) std::fclose(csv_);
}

void MapLocalization::AddFix(const GpsMeasurement& fix) {
  const Eigen::Vector3d p = map_->georeference.T_enu_map.inverse() * fix.p_enu;
  prior_map_xy_ = p.head<2>();
  fixes_.push_back(fix);
}

MapExtensionReport MapLocalization::Extend(const SessionMapRecorder& recorder,
                                           const SessionMapInput& meta, MapCloud dense,
                                           const MapExtensionConfig& config,
                                           SessionMap* map) const {
  const Georeference& g = map_->georeference;
  const Eigen::Isometry3d T_map_enu = g.T_enu_map.inverse();
  Trajectory in_map = meta.final_poses;
  for (StampedPose& p : in_map) p.T_world_body = T_map_enu * p.T_world_body;
  TransformCloud(T_map_enu, &dense);
  // The fixes stay in the map's ENU; their antenna_map comes from the poses in the map frame.
  SessionMapInput in{in_map};
  in.georeferenced = g.georeferenced;
  in.latitude_deg = g.latitude_deg;
  in.longitude_deg = g.longitude_deg;
  in.altitude_m = g.altitude_m;
  if (g.georeferenced) in.measurements = &fixes_;
  in.gnss_lever_arm_m = meta.gnss_lever_arm_m;
  in.dataset = meta.dataset;
  in.start_time_utc = meta.start_time_utc;
  in.galio_version = meta.galio_version;
  const SessionMap addition = recorder.Build(in, std::move(dense));
  std::vector<bool> registered;
  for (const MapKeyframe& k : addition.keyframes) registered.push_back(RegisteredAt(k.t));
  return ExtendMap(addition, registered, config, map);
}

std::optional<Eigen::Isometry3d> MapLocalization::Add(double t, const FeatureCloud& features_imu,
                                                      const Eigen::Isometry3d& T_odom_imu,
                                                      bool recovered, double* ms) {
  const auto start = WallClock::now();
  if (recovered) {  // the odometry was re-anchored: its frame is no longer the one found
    if (tracker_.state() == MapTrackState::kTracking) {
      events_->Add({t, 0, "map_lost", "searching",
                    "the odometry was re-anchored (recovery); relocalising in " + map_dir_});
      ++summary_.lost;
    }
    tracker_.Reset();
    ++segment_;
  }
  const MapTrackResult r = tracker_.Update(features_imu, T_odom_imu, prior_map_xy_);
  *ms = SecondsSince(start) * 1e3;
  if (r.attempt) {
    ++attempts_since_found_;
  } else if (r.T_map_imu) {
    ms_.push_back(*ms);  // a tracked revolution's cost (an attempt costs a search)
  }
  Say(t, r);
  trajectory_.Add(t, T_odom_imu, segment_,
                  r.registered ? r.T_map_imu : std::optional<Eigen::Isometry3d>());
  if (r.registered) registered_t_.push_back(t);
  if (r.T_map_imu) {
    ++summary_.revolutions;
    summary_.registered += r.registered;
  }
  const Eigen::Isometry3d T = r.T_map_imu.value_or(Eigen::Isometry3d::Identity());
  const Eigen::Quaterniond q(T.rotation());
  std::fprintf(csv_, "%.6f,%s,%s,%d,%.3f,%.4f,%.4f,%.4f,%.7f,%.7f,%.7f,%.7f,%.3f\n", t,
               MapTrackStateName(r.state),
               r.attempt ? RelocalizationOutcomeName(r.attempt->outcome) : "", r.registered ? 1 : 0,
               r.match_fraction, T.translation().x(), T.translation().y(), T.translation().z(),
               q.x(), q.y(), q.z(), q.w(), *ms);
  if (!r.T_map_imu) return std::nullopt;
  return map_->georeference.T_enu_map * *r.T_map_imu;
}

void MapLocalization::Say(double t, const MapTrackResult& r) {
  char detail[240];
  if (r.relocalized) {
    const Eigen::Vector3d p = r.T_map_imu->translation();
    std::snprintf(detail, sizeof detail,
                  "found in %s at (%.1f, %.1f) m after %d attempts, %.0f %% of the features "
                  "matched",
                  map_dir_.c_str(), p.x(), p.y(), attempts_since_found_, 100 * r.match_fraction);
    events_->Add({t, 0, "map_found", "tracking", detail});
    if (!summary_.found_t) summary_.found_t = t;
    ++summary_.relocalizations;
    attempts_since_found_ = 0;
  }
  if (r.lost) {
    std::snprintf(detail, sizeof detail,
                  "the map registration was rejected %d revolutions in a row; relocalising",
                  lost_after_);
    events_->Add({t, 0, "map_lost", "searching", detail});
    ++summary_.lost;
  }
}

bool MapLocalization::RegisteredAt(double t) const {
  const auto it = std::lower_bound(registered_t_.begin(), registered_t_.end(), t - 1e-6);
  return it != registered_t_.end() && *it <= t + 1e-6;
}

void MapLocalization::TransformOdometry(const Eigen::Isometry3d& T_new_old) {
  tracker_.TransformOdometry(T_new_old);
  trajectory_.TransformOdometry(T_new_old);
}

Trajectory MapLocalization::Finish() {
  const bool ok = std::ferror(csv_) == 0;
  const bool closed = std::fclose(csv_) == 0;
  csv_ = nullptr;
  if (!ok || !closed) throw std::runtime_error("write failed in " + run_.target());
  const Trajectory in_map = trajectory_.Poses();
  if (in_map.empty()) return {};
  WriteTum(run_.Path("trajectory_map.tum"), in_map);
  Trajectory in_enu = in_map;
  for (StampedPose& p : in_enu) p.T_world_body = map_->georeference.T_enu_map * p.T_world_body;
  const Georeference& g = map_->georeference;
  if (g.georeferenced) {
    WriteOriginYaml(run_.Path(kMapOriginFile), g.latitude_deg, g.longitude_deg, g.altitude_m);
    const LocalEnu enu(g.latitude_deg, g.longitude_deg, g.altitude_m);
    std::string wgs = "t,latitude,longitude,height\n";
    char line[128];
    for (const StampedPose& p : in_enu) {
      const Eigen::Vector3d lla = enu.ToGeodetic(p.T_world_body.translation());
      std::snprintf(line, sizeof line, "%.6f,%.9f,%.9f,%.4f\n", p.t, lla.x(), lla.y(), lla.z());
      wgs += line;
    }
    WriteTextOrThrow(run_.Path("trajectory_wgs84.csv"), wgs);
  }
  return in_enu;
}

MapLocalizationSummary MapLocalization::summary() const {
  MapLocalizationSummary s = summary_;
  if (!ms_.empty()) {
    std::vector<double> ms = ms_;
    std::nth_element(ms.begin(), ms.begin() + (ms.size() - 1) / 2, ms.end());
    s.median_ms = ms[(ms.size() - 1) / 2];
  }
  return s;
}

}  // namespace galio
