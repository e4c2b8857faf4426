// A run localised in a saved map (`--map MAPDIR`): the map tracker (estimator/relocalization/
// map_tracker.h) fed by the run pipeline revolution by revolution, its events, map_tracking.csv,
// and the run's poses in the map's frames.
//
// Frames: the tracker works in the map frame; the run's outputs are in the map's ENU
// (T_enu_map of its georeference, identity for a map of one session) and in WGS84 through
// the map's origin. trajectory_map.tum keeps the map frame itself. The receiver's fixes, in
// the map's ENU, are only a search prior here: the map's georeference is the run's.
#pragma once

#include <Eigen/Geometry>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "apps/session_map_recorder.h"
#include "common/run_events.h"
#include "common/stamped_pose.h"
#include "drivers/files/staged_directory.h"
#include "estimator/estimator_config.h"
#include "estimator/mapping/session_map.h"
#include "estimator/relocalization/map_frame_trajectory.h"
#include "estimator/relocalization/map_tracker.h"

namespace galio {

struct MapLocalizationSummary {
  std::optional<double> found_t;  // [s] the first relocalisation, when any
  int relocalizations = 0, lost = 0;
  int revolutions = 0, registered = 0;  // tracked revolutions; with an accepted registration
  double median_ms = 0;   // the tracker's time per tracked revolution, searches aside [ms]
  size_t map_points = 0;  // in the tracker's voxel map of all keyframes
};

// `--map DIR`'s saved map, read before a run writes anything; null for an empty DIR. Throws
// InputError for a map that cannot be read or has no keyframes.
std::shared_ptr<const SessionMap> ReadMapForRun(const std::string& dir);

class MapLocalization {
 public:
  // Opens map_tracking.csv in `run`'s staging folder. Throws std::runtime_error when it cannot.
  MapLocalization(std::shared_ptr<const SessionMap> map, const std::string& map_dir,
                  const EstimatorConfig& config, const StagedDirectory& run, EventLog* events);
  ~MapLocalization();
  MapLocalization(const MapLocalization&) = delete;
  MapLocalization& operator=(const MapLocalization&) = delete;

  // A receiver fix in the map's ENU: the next searches look near it, and --extend adds it to
  // the map with the session.
  void AddFix(const GpsMeasurement& fix);
  // One revolution; returns its pose in the map's ENU when tracking, and the tracker's time.
  std::optional<Eigen::Isometry3d> Add(double t, const FeatureCloud& features_imu,
                                       const Eigen::Isometry3d& T_odom_imu, bool recovered,
                                       double* ms);
  void TransformOdometry(const Eigen::Isometry3d& T_new_old);
  bool tracking() const { return tracker_.state() == MapTrackState::kTracking; }
  // Whether the revolution at t (to a microsecond) was registered against the map.
  bool RegisteredAt(double t) const;

  // Every revolution that can be put in the map, in the map's ENU (map_frame_trajectory.h);
  // empty when the vehicle was never found. Writes trajectory_map.tum, origin.yaml and
  // trajectory_wgs84.csv, closes map_tracking.csv.
  Trajectory Finish();
  MapLocalizationSummary summary() const;
  // --extend, after Finish(): the run's session (keyframes from `recorder`, at the final poses
  // in the map frame; the fixes; `dense` in the map's ENU) added to *map (map_extension.h).
  // `meta` gives the final poses (the map's ENU, as Finish() returned them), the dataset and
  // version, and the lever arm.
  MapExtensionReport Extend(const SessionMapRecorder& recorder, const SessionMapInput& meta,
                            MapCloud dense, const MapExtensionConfig& config,
                            SessionMap* map) const;
  const SessionMap& map() const { return *map_; }

 private:
  void Say(double t, const MapTrackResult& r);

  std::shared_ptr<const SessionMap> map_;
  std::string map_dir_;
  const StagedDirectory& run_;
  EventLog* events_;
  MapTracker tracker_;
  int lost_after_;
  MapFrameTrajectory trajectory_;
  std::optional<Eigen::Vector2d> prior_map_xy_;
  int segment_ = 0;
  int attempts_since_found_ = 0;
  std::FILE* csv_ = nullptr;
  MapLocalizationSummary summary_;
  std::vector<double> ms_;
  std::vector<double> registered_t_;  // in time order
  std::vector<GpsMeasurement> fixes_;
};

}  // namespace galio
