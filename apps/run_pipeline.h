// One run of the full system, revolution by revolution: the LiDAR-inertial estimator, the GPS
// pose graph, the map builder, and the files a run writes (trajectories, timing.csv,
// status.csv, gps.csv, origin.yaml, trajectory_wgs84.csv, map.pcd, events.csv). `galio estimate`
// feeds it from a dataset folder and `galio live` from the devices; both give the same outputs.
// status.csv's columns, their formats and meanings: kStatusColumns in status_table.cc.
//
// Feed in time order: the IMU up to (and one sample past) a revolution's last firing, then the
// revolution. Fixes may come at any time before the first revolution after them; each waits
// until a revolution at or after its time has joined the pose graph.
//
// Events: the pipeline owns the run's EventLog (events()); any stage adds what it survived
// there (the estimator's sensor gaps, GPS outages found here, and what other stages add), each
// printed as it comes (run_event_output.h) and written to events.csv by Finish.
#pragma once

#include <Eigen/Geometry>
#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/map_ingest.h"
#include "apps/map_localization.h"
#include "apps/session_map_recorder.h"
#include "common/local_enu.h"
#include "common/run_event_text.h"
#include "common/run_events.h"
#include "common/stamped_pose.h"
#include "drivers/dataset/dataset_reader.h"
#include "drivers/files/staged_directory.h"
#include "estimator/estimator.h"
#include "estimator/gnss/gps_pose_graph.h"
#include "estimator/loop/loop_closer.h"
#include "estimator/mapping/map_builder.h"

namespace galio {

struct PipelineOptions {
  std::string name = "estimate";  // prefix of the messages on stderr
  bool quiet = false;             // no message when the GPS aligns
  bool write_map = true;          // map.pcd (the baselines of `galio run` skip it)
  bool use_gps = true;
  // The ENU origin; nullopt: the first fix with a position (a live receiver, a log without
  // a declared origin).
  std::optional<DatasetOrigin> origin;
  // The origin is the start point on the road (a dataset's declared origin): the odometry
  // frame's ENU height is then the IMU's height above the road at the first revolution.
  // Otherwise it is start_height_m.
  bool origin_on_road = false;
  double start_height_m = 0;  // [m] ENU height of the first IMU pose without origin_on_road
  // What the saved map (RUN/map/, with write_map) records of the session.
  std::string dataset, start_time_utc, galio_version;
  // Localise in this saved map (`--map`): the outputs are in its frame (map_localization.h)
  // and the fixes only a search prior; no RUN/map/ of the session.
  std::shared_ptr<const SessionMap> map;
  std::string map_dir;
  // With `map` and write_map: the session added to it (map_extension.h), handed back in
  // PipelineSummary::extended_map for the caller to write.
  bool extend = false;
};

struct PipelineSummary {
  int revolutions = 0;                                // with an estimate
  double median_ms = 0, p99_ms = 0;                   // per revolution
  int gps_fixes = 0, gps_used = 0, gps_rejected = 0;  // usable fixes given; their verdicts
  bool gps_aligned = false;
  size_t final_poses = 0;    // in trajectory.tum
  int recoveries = 0;        // the odometry was re-anchored on the LiDAR (status "recovered")
  LoopStats loops;           // loop closures searched, accepted (GPS runs)
  int outages_smoothed = 0;  // LiDAR outages re-solved (runs without GPS)
  double smoother_ms = 0;    // what that took in all [ms]
  // Window, GPS pose-graph and outage-smoother solves whose answer Ceres could not use, the
  // final ones included; each kept the previous estimate (status.csv: solve).
  int failed_solves = 0;
  std::vector<RunEvent> events;               // what the run survived, in time order
  std::map<std::string, int> event_counts;    // by kind
  std::optional<MapLocalizationSummary> map;  // runs localised in a saved map
  std::shared_ptr<SessionMap> extended_map;   // PipelineOptions::extend: the map with the run
  MapExtensionReport extension;
};

class RunPipeline {
 public:
  // Opens timing.csv and status.csv in `run`'s staging folder (committed by the caller).
  // Throws std::runtime_error when they cannot be written.
  RunPipeline(const EstimatorConfig& config, const Eigen::Isometry3d& T_imu_lidar,
              const Eigen::Vector3d& gnss_lever_arm_m, const PipelineOptions& options,
              const StagedDirectory& run);
  ~RunPipeline();
  RunPipeline(const RunPipeline&) = delete;
  RunPipeline& operator=(const RunPipeline&) = delete;

  void AddImu(const ImuSample& sample) { estimator_.AddImu(sample); }
  // The run's events; any stage may add to it from any thread.
  EventLog& events() { return events_; }
  // A receiver fix on the run's clock. Fixes without a position or below the quality
  // thresholds are dropped; the first one with a position sets the origin when none is given.
  void AddFix(const GnssFix& fix);
  // One revolution: estimator, pose graph, map; a row in timing.csv and status.csv.
  std::optional<ScanEstimate> AddScan(const LidarScan& scan);
  // The same with its features extracted already (Estimator::AddScan's second form).
  std::optional<ScanEstimate> AddScan(const LidarScan& scan, const ScanFeatures& features,
                                      double frontend_ms);
  // The final whole-drive optimisation and every output file. Throws std::runtime_error when
  // the estimator never initialised or a file cannot be written.
  PipelineSummary Finish();

  // For a live display: the last revolution's estimate and the pose as output (ENU once the
  // GPS is aligned; in a saved map its ENU, none until found there), and the graph's counts.
  const std::optional<ScanEstimate>& last_estimate() const { return last_; }
  const std::optional<Eigen::Isometry3d>& last_pose() const { return last_pose_; }
  const GpsPoseGraph& graph() const { return graph_; }
  int gps_fixes() const { return gps_fixes_; }
  // What the run survived (common/run_events.h); Finish() adds the GPS graph's.
  const EventLog& events() const { return events_; }
  size_t pending_fixes() const { return pending_fixes_.size(); }

 private:
  // What both AddScan forms do once the estimator has run.
  std::optional<ScanEstimate> AfterEstimate(const LidarScan& scan, std::optional<ScanEstimate> e);
  void SetStartHeight(const LidarScan& scan);
  // A pending fix's Doppler velocity near the revolution's end, turned into the odometry frame,
  // to the estimator before it processes the revolution (gps.velocity_aiding).
  void FeedVelocity(const LidarScan& scan);
  // The estimator's events into the log; a gap in the fixes joining the graph at t.
  void TakeEstimatorEvents(bool final);
  void CheckGpsOutage(double t_fix, double t_revolution);
  // One line on stderr when the GPS is judged wrong, one when it agrees again.
  void SayGpsJudgedWrong();
  void AddToMap(const LidarScan& scan, double t, const Eigen::Isometry3d& T_world_imu);
  // map.pcd's revolutions and the saved map's keyframes.
  void AddToMap(const LidarScan& scan, const ScanEstimate& e);
  // Solves whose answer was unusable so far, by solver (the window's are counted per row).
  struct SolveCounts {
    int gps = 0, smoother = 0;
  };
  SolveCounts FailedSolves() const;
  // status.csv's `solve` for a revolution: "ok", or which solves failed since `before`.
  std::string SolveOutcome(const ScanEstimate& e, const SolveCounts& before);
  // timing.csv's and status.csv's rows (the columns: kStatusColumns in status_table.cc).
  void WriteRows(const ScanEstimate& e, double gps_ms, double loop_ms, double map_ms,
                 double track_ms, const std::string& solve);
  // A run in a saved map: the fixes up to the revolution become the search prior, and the
  // tracker places the revolution. Returns its pose in the map's ENU when tracking.
  std::optional<Eigen::Isometry3d> TrackInMap(const ScanEstimate& e, double* ms);
  // The odometry pose joins the GPS graph, then every fix up to the revolution's time; returns
  // the graph's latest pose.
  Eigen::Isometry3d FuseGps(const ScanEstimate& e);
  void CloseTables();
  void WriteGpsOutputs(const Trajectory& final_poses) const;
  void WriteMap(const Trajectory& poses);
  void WriteSessionMap(const Trajectory& poses, MapCloud dense) const;
  // PipelineOptions::extend: the run as an addition to the map (poses in the map's ENU).
  void ExtendMap(const Trajectory& poses, MapCloud dense);
  // A run in a map: its final poses (the odometry's when never found), its summary.
  Trajectory FinishInMap(PipelineSummary* summary);

  EstimatorConfig config_;
  Eigen::Isometry3d T_imu_lidar_;
  PipelineOptions options_;
  const StagedDirectory& run_;
  Estimator estimator_;
  GpsPoseGraph graph_;
  std::optional<LoopCloser> loops_;                // GPS runs with loop closure enabled
  std::optional<OutageSmoother> smoother_;         // runs without GPS, unless disabled
  std::optional<MapIngest> map_;                   // when writing the map
  std::optional<MapKeyframes> map_keyframes_;      // which revolutions it gets
  std::optional<SessionMapRecorder> session_map_;  // RUN/map/, when writing the map
  std::optional<MapLocalization> in_map_;          // with PipelineOptions::map
  std::optional<LocalEnu> enu_;
  std::optional<DatasetOrigin> origin_;
  std::deque<GpsMeasurement> pending_fixes_;  // not yet at or before a revolution's time
  Eigen::Vector3d gnss_lever_arm_m_;
  std::shared_ptr<SessionMap> extended_map_;
  MapExtensionReport extension_;
  int gps_fixes_ = 0;
  bool start_height_set_ = false, said_aligned_ = false, said_gps_wrong_ = false;

  Trajectory odometry_, online_;
  std::vector<double> ms_;
  int recoveries_ = 0;
  int failed_window_solves_ = 0;
  FILE* timing_ = nullptr;
  FILE* status_ = nullptr;
  std::optional<ScanEstimate> last_;
  std::optional<Eigen::Isometry3d> last_pose_;
  EventLog events_;
  EventPrinter printer_;
  std::optional<double> gps_seen_t_;  // [s] the last fix joined (first: the first revolution)
};

}  // namespace galio
