#include "sim/simulation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <future>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "common/local_enu.h"
#include "common/stop_request.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "drivers/files/params_yaml.h"
#include "drivers/velodyne/vlp16_pcap_recorder.h"
#include "estimator/spline/se3_spline.h"
#include "sensor_models/gnss/fix_error_stats.h"
#include "sensor_models/gnss/utc_time.h"
#include "sensor_models/random.h"
#include "sim/dataset_meta.h"
#include "sim/dataset_pictures.h"
#include "sim/dataset_writer.h"
#include "sim/device_streams.h"
#include "sim/pose_recorder.h"
#include "sim/ray_caster.h"
#include "sim/scene.h"
#include "sim/sensor_streams.h"
#include "sim/session.h"
#include "sim/simulation_lidar.h"
#include "sim/truth_feed.h"
#include "sim/vehicle_sim.h"

namespace galio {
namespace {

using Clock = WallClock;

Se3Spline FitTruth(const Trajectory& poses) {
  Se3Spline spline(poses.front().t, kTruthKnotSpacing);
  for (const StampedPose& p : poses) spline.Push(p.T_world_body);
  return spline;
}

// IMU samples and NMEA epochs of a run, in time order, with how long they took to compute.
struct ImuGnssRecord {
  std::vector<ImuSample> imu;
  std::vector<std::string> nmea;
  int gnss_invalid = 0;
  FixErrorSummary gnss_error;  // the valid fixes against the true antenna
  double wall_s = 0;
};

ImuGnssRecord SynthesizeImuGnss(const Se3Spline& truth, const SimConfig& config,
                                const RayQuery& world, const LocalEnu& origin, double start_unix,
                                uint64_t seed) {
  const auto begin = Clock::now();
  ImuGnssRecord out;
  ImuStream(config.imu, seed).EmitUntil(truth, true, &out.imu);
  // GNSS at whole UTC seconds, from the antenna on the lever arm.
  std::vector<GnssEpochRecord> epochs;
  GnssStream(config.gps, origin, start_unix, seed, config.extrinsics.gnss_lever_arm_m)
      .EmitUntil(truth, true, world, &epochs);
  FixErrorStats fix_errors;
  for (GnssEpochRecord& epoch : epochs) {
    out.nmea.push_back(std::move(epoch.sentences));
    if (epoch.valid) {
      fix_errors.Add(epoch.antenna_fix_enu, epoch.antenna_true_enu);
    } else {
      ++out.gnss_invalid;
    }
  }
  out.gnss_error = fix_errors.Summarize();
  out.wall_s = Seconds(begin, Clock::now());
  return out;
}

// What the drive task produces: the pose record, its spline, and what needs the whole truth:
// the IMU and GNSS measurements, the truth's samples and the reference solution.
struct DriveRecord {
  Trajectory poses;
  std::optional<Se3Spline> truth;
  ImuGnssRecord imu_gnss;
  Trajectory truth_samples, reference;
  double wall_s = 0;          // drive and spline fit [s]
  double wall_samples_s = 0;  // truth samples and reference [s]
};

// Drives the route, handing each pose to `feed` and closing it at the end (also on failure),
// then fits the truth and derives the rest of the DriveRecord from it. A stop request
// (common/stop_request.h) ends the drive at its next pose and the IMU and GNSS at their next
// sample.
DriveRecord DriveAndSense(const Scene& scene, const SimulationRequest& request,
                          const RayQuery& world, const LocalEnu& origin, double start_unix,
                          TruthFeed* feed, const std::function<void(double)>& progress) {
  const auto begin = Clock::now();
  DriveRecord r;
  try {
    r.poses = DriveRoute(scene, request.config.vehicle, request.duration_s, kTruthKnotSpacing,
                         progress, [feed](const StampedPose& p) {
                           ThrowIfStopRequested();
                           feed->Append(p);
                         });
  } catch (...) {
    feed->Close(false);
    throw;
  }
  const bool enough = r.poses.size() >= 8;
  feed->Close(enough);
  if (!enough) throw std::runtime_error("the drive is too short to simulate sensors");
  r.truth.emplace(FitTruth(r.poses));
  r.wall_s = Seconds(begin, Clock::now());
  r.imu_gnss = SynthesizeImuGnss(*r.truth, request.config, world, origin, start_unix, request.seed);
  const auto samples_begin = Clock::now();
  r.truth_samples = SampleTruth(*r.truth, request.config.ground_truth_rate_hz);
  r.reference = ReferenceIns(*r.truth, request.config.reference, request.seed);
  r.wall_samples_s = Seconds(samples_begin, Clock::now());
  return r;
}

// What the stages of one simulation share: the request and the world they simulate in.
struct SimulationSetup {
  const SimulationRequest& request;
  const Scene& scene;
  const RayCaster& world;
  const LocalEnu& origin;
  const Vlp16Model& lidar;
  const Eigen::Isometry3d& T_imu_lidar;
  double start_unix;
  TruthFeed* feed;
};

using ReportFn = std::function<void(const std::string& stage, double fraction)>;
using ScanWriter = std::function<void(int k, const LidarScan& scan)>;

// How lidar.pcap encodes the scans: as the simulated sensor turns.
Vlp16EncoderConfig PcapEncoder(const SimConfig& config) {
  Vlp16EncoderConfig encoder;
  encoder.rpm = config.lidar.rpm;
  encoder.start_azimuth_deg = config.lidar.start_azimuth_deg;
  return encoder;
}

struct DrivenAndScanned {
  DriveRecord record;
  LidarStageResult scans;
  double wall_lidar_s = 0;  // [s]
};

// One thread: the drive, then the LiDAR.
DrivenAndScanned DriveThenScan(const SimulationSetup& s, const ScanWriter& write_scan,
                               const ReportFn& report) {
  DrivenAndScanned out;
  report("drive", 0);
  out.record = DriveAndSense(s.scene, s.request, s.world, s.origin, s.start_unix, s.feed,
                             [&](double f) { report("drive", 0.05 * f); });
  const auto t_lidar_begin = Clock::now();
  const int revolutions = s.feed->Revolutions();
  out.scans = RunLidarStage(*s.feed, s.lidar, s.T_imu_lidar, s.world, 1, write_scan, [&](int k) {
    report("lidar", 0.1 + 0.85 * (k + 1) / std::max(1, revolutions));
  });
  out.wall_lidar_s = Seconds(t_lidar_begin, Clock::now());
  return out;
}

// More threads: the drive on a thread of its own, the LiDAR following it revolution by
// revolution.
DrivenAndScanned DriveWhileScanning(const SimulationSetup& s, const ScanWriter& write_scan,
                                    const ReportFn& report) {
  DrivenAndScanned out;
  std::atomic<double> drive_fraction{0.0};
  auto pending = std::async(std::launch::async, [&] {
    return DriveAndSense(s.scene, s.request, s.world, s.origin, s.start_unix, s.feed,
                         [&](double f) { drive_fraction = f; });
  });
  const auto t_lidar_begin = Clock::now();
  TruthFeed& feed = *s.feed;
  out.scans = RunLidarStage(feed, s.lidar, s.T_imu_lidar, s.world, s.request.threads, write_scan,
                            [&](int k) {
                              // The total is known only once the drive has ended: estimate it.
                              const double f = std::max(drive_fraction.load(), 0.01);
                              const double total = std::max(k + 1.0, feed.Revolutions() / f);
                              report("drive+lidar", 0.05 + 0.9 * (k + 1) / total);
                            });
  out.wall_lidar_s = Seconds(t_lidar_begin, Clock::now());
  out.record = pending.get();
  return out;
}

void SummarizeDrive(const DrivenAndScanned& driven, SimulationSummary* summary) {
  const Trajectory& poses = driven.record.poses;
  summary->simulated_s = driven.record.truth->max_time();
  for (size_t i = 1; i < poses.size(); ++i) {
    summary->route_length_m +=
        (poses[i].T_world_body.translation() - poses[i - 1].T_world_body.translation()).norm();
  }
  summary->revolutions = driven.scans.revolutions;
  summary->points = driven.scans.points;
}

// imu.csv, gnss.nmea and, with request.device_streams, the devices' byte streams (returns
// their meta.yaml section).
YAML::Node WriteImuGnss(const ImuGnssRecord& imu_gnss, const SimulationRequest& request,
                        DatasetWriter* writer, SimulationSummary* summary) {
  for (const ImuSample& sample : imu_gnss.imu) writer->AddImu(sample);
  for (const std::string& sentences : imu_gnss.nmea) writer->AddNmea(sentences);
  YAML::Node device_streams;
  if (request.device_streams) {
    device_streams = WriteDeviceStreams(request.config, imu_gnss.imu, *writer);
  }
  summary->imu_samples = static_cast<int>(imu_gnss.imu.size());
  summary->gnss_epochs = static_cast<int>(imu_gnss.nmea.size());
  summary->gnss_invalid = imu_gnss.gnss_invalid;
  summary->gnss_error = imu_gnss.gnss_error;
  return device_streams;
}

// The view from above with the driven truth, and the revolution a third into the drive.
void RenderPictures(const SimulationSetup& s, const Trajectory& truth_samples,
                    const DatasetWriter& writer, SimulationSummary* summary) {
  // The picture's revolution simulated once more: the same scan as in the dataset.
  LidarScan picture;
  if (summary->revolutions > 0) {
    ScanRevolution(*s.feed, summary->revolutions / 3, s.lidar, s.T_imu_lidar, s.world, &picture);
  }
  try {
    RenderDatasetPictures(s.scene, truth_samples, picture, writer.StagedPath("scene_top.png"),
                          writer.StagedPath("lidar_scan.png"));
  } catch (const std::exception& e) {
    // Pictures are for people; a machine without EGL still gets the dataset.
    summary->render_error = e.what();
  }
}

}  // namespace

Eigen::Isometry3d ExtrinsicsConfig::T_imu_lidar() const {
  const Eigen::Vector3d r = DegToRad(lidar_rpy_deg);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = lidar_translation_m;
  return T;
}

SimulationSummary RunSimulation(const SimulationRequest& request, const ProgressFn& progress) {
  const SimConfig& config = request.config;
  const double start_unix = ParseIso8601Utc(config.start_time_utc);
  SimulationSummary summary;
  const auto t_begin = Clock::now();
  const ReportFn report = [&](const std::string& stage, double f) {
    if (progress) progress(stage, std::min(1.0, std::max(0.0, f)));
  };

  if (request.device_streams) CheckDeviceStreams(config);
  // The writer checks the output folder before any work is done.
  DatasetWriter writer(request.out_dir, request.overwrite, request.kitti);
  const Scene scene =
      SessionScene(LoadScene(request.scene, SceneSeed(config.session, request.seed)),
                   config.session, request.seed);
  const auto t_loaded = Clock::now();

  // 1. The world (the LiDAR needs it from the first revolution on, the GNSS later).
  const RayCaster world(scene);
  const LocalEnu origin(scene.origin.latitude, scene.origin.longitude, scene.origin.altitude);
  const Vlp16Model lidar(config.lidar, request.seed);
  const Eigen::Isometry3d T_imu_lidar = config.extrinsics.T_imu_lidar();
  TruthFeed feed(kTruthKnotSpacing, config.lidar_start_s, lidar.period_s());
  const auto t_world = Clock::now();
  const SimulationSetup setup{request, scene, world, origin, lidar, T_imu_lidar, start_unix, &feed};

  // 2. Drive the route (its smooth pose record is the ground truth), then the IMU and GNSS;
  // 3. the LiDAR: every firing from the pose at its own time, so motion distortion is real.
  // With one thread these run one after the other; with more the drive has a thread of its
  // own and the LiDAR follows it revolution by revolution.
  // With request.pcap the scans also go to lidar.pcap as the VLP-16's data packets.
  std::optional<Vlp16PcapRecorder> pcap;
  if (request.pcap) pcap.emplace(writer.StagedPath("lidar.pcap"), PcapEncoder(config), start_unix);
  const ScanWriter write_scan = [&](int k, const LidarScan& scan) {
    ThrowIfStopRequested();  // once a revolution; the drive and the LiDAR workers stop with it
    writer.AddScan(k, scan);
    if (pcap) pcap->AddScan(scan);
  };
  const DrivenAndScanned driven = request.threads <= 1
                                      ? DriveThenScan(setup, write_scan, report)
                                      : DriveWhileScanning(setup, write_scan, report);
  const DriveRecord& record = driven.record;
  summary.wall_lidar_s = driven.wall_lidar_s;
  summary.wall_drive_s = Seconds(t_begin, t_loaded) + record.wall_s;
  SummarizeDrive(driven, &summary);

  // 4. The IMU and GNSS files.
  const auto t_imu_written = Clock::now();
  const YAML::Node device_streams = WriteImuGnss(record.imu_gnss, request, &writer, &summary);
  const auto t_written = Clock::now();
  // Building the world, computing and writing (the computing overlapped the LiDAR when
  // threads > 1).
  summary.wall_sensors_s =
      Seconds(t_loaded, t_world) + record.imu_gnss.wall_s + Seconds(t_imu_written, t_written);

  // 5. Truth, reference and pictures.
  ThrowIfStopRequested();
  writer.WriteGroundTruth(record.truth_samples);
  writer.WriteReferenceIns(record.reference);
  if (request.render) {
    ThrowIfStopRequested();
    report("render", 0.96);
    RenderPictures(setup, record.truth_samples, writer, &summary);
  }
  summary.wall_render_s = record.wall_samples_s + Seconds(t_written, Clock::now());

  // 6. meta.yaml last: it describes what was written.
  writer.WriteMeta(DatasetMeta({scene, config, request.seed, lidar.period_s(), T_imu_lidar,
                                request.device_streams, device_streams},
                               summary));
  if (pcap) pcap->Close();
  ThrowIfStopRequested();  // the last moment the dataset can still be left unwritten
  writer.Commit();
  summary.wall_total_s = Seconds(t_begin, Clock::now());
  report("done", 1.0);
  return summary;
}

}  // namespace galio
