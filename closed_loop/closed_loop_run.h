// A closed-loop drive: the simulator steps the car, its sensors' data go to the full estimator
// (GPS-aided, the same run pipeline `galio estimate` and `galio live` use) as simulated time
// advances, and the car's controller steers on galio's output: the pose at the IMU rate in the
// route frame (localization_output.h), published processing_s after each revolution and
// delivered latency_s later. One process, no dataset written unless asked for.
//
// Each physics step, in a fixed order: (1) the controller at t gets the output at t - latency;
// (2) the IMU samples and GNSS epochs the step made computable go to the estimator (as the
// recording would hold them, recorded_form.h) and to the output; (3) each revolution whose
// estimate is due by t (its end + processing_s) is ray-cast and estimated. Only the ray casting
// runs on more threads, and it does not depend on how many: the same request gives the same
// drive on any machine.
//
// Safe stop: when the output is missing, older than max_estimate_age_s, or the estimator has
// failed max_failed_revolutions registrations in a row, the controller brakes to a stop and
// drives no more; the drive ends once the car has stood still stop_hold_s.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "closed_loop/closed_loop_config.h"
#include "closed_loop/scenario.h"
#include "common/run_events.h"
#include "sensor_models/gnss/fix_error_stats.h"

namespace galio {

struct DriveRequest {
  std::string scene = "industrial";  // scene name or YAML path
  uint64_t seed = 1;
  double duration_s = 0;  // <= 0: the whole route
  DriveConfig config;
  std::string out_dir;     // the run: the pipeline's files, truth.tum, controller.csv, drive.json
  std::string record_dir;  // "": no recording; else the dataset of the drive
  bool overwrite = false;
  bool write_map = true;
  bool quiet = false;
  int threads = 1;  // ray-casting threads (the drive does not depend on it)
  // From a scenario: its traffic and laps (nullptr: the scene as it is) and the devices'
  // faults. (A wrong extrinsic is config.closed_loop.extrinsic_error.)
  const Scenario* scenario = nullptr;
  std::vector<DeviceFault> faults;
  // Localise in this saved map (run_pipeline.h, PipelineOptions::map): once found, the
  // controller's pose comes from tracking in the map, not from the GPS graph.
  std::shared_ptr<const SessionMap> map;
  std::string map_dir;
};

// One device fault and what the estimator reported of it: the first of its events (the kinds
// that fault causes, events.csv) from its start to 10 s after its end.
struct FaultReport {
  DeviceFault fault;
  bool expects_event = false;  // the estimator is meant to report this kind of fault
  bool detected = false;
  double reported_t = 0;  // [s] the event's time
  std::string kind, action, detail;
};

struct DriveSummary {
  double simulated_s = 0, wall_s = 0;  // [s]
  bool completed = false;              // the car reached the end of the route (or duration)
  std::string ended_because;           // why not, when not
  bool safe_stop = false;
  double safe_stop_t = 0;  // [s]
  std::string safe_stop_reason;
  // The true rear axle against the path, while driving [m]; fraction of the path driven.
  double cross_track_mean_m = 0, cross_track_max_m = 0, route_fraction = 0;
  // What the controller got against the truth at the same time, horizontal [m].
  double localization_mean_m = 0, localization_max_m = 0;
  int revolutions = 0, skipped_revolutions = 0;
  double median_ms = 0, p99_ms = 0;  // the estimator per revolution (wall clock)
  bool gps_aligned = false;
  int gps_fixes = 0, gps_used = 0, gps_rejected = 0;
  // The receiver's valid fixes against the true antenna (CEP, p95), and the share of the
  // satellites in its fixes received only by a reflection [%] (NaN: none used).
  FixErrorSummary gps_error;
  double gps_nlos_pct = 0;
  // The closest approach to an obstacle [m] (<= 0: a collision), which and when.
  double clearance_min_m = 0, clearance_t = 0;
  std::string closest_obstacle;
  bool collision = false;
  std::vector<FaultReport> faults;
  std::vector<RunEvent> events;  // all the run's (events.csv)
  // The final estimate (trajectory.tum) against the truth: in ENU as it is (meaningless when
  // the GPS never aligned), SE(3)-aligned, and its relative error over 100 m [m, %]; NaN where
  // the drive was too short.
  double ape_enu_mean_m = 0, ape_enu_max_m = 0, ape_se3_mean_m = 0, ape_se3_max_m = 0;
  double rpe_100m_pct = 0;
  // A scenario's verdict: every criterion met (true without a scenario).
  bool passed = true;
  std::vector<std::string> failed_criteria;  // "name: measured (expected)"
};

using DriveProgressFn = std::function<void(double fraction)>;

// The drive a scenario describes (`scenario` must outlive it): its scene, seed, duration,
// traffic, laps, faults and parameters, without the map (a scenario judges the drive).
// Throws ConfigError for a parameter that does not apply.
DriveRequest ScenarioRequest(const Scenario& scenario);

// Throws ConfigError for a bad request (exit 2), std::runtime_error for a failure of the
// simulation or the estimator; then nothing is left under out_dir or record_dir.
DriveSummary RunClosedLoop(const DriveRequest& request, const DriveProgressFn& progress);

}  // namespace galio
