#include "sim/simulation.h"

#include <chrono>
#include <cmath>
#include <random>

#include "estimator/common/params_yaml.h"
#include "estimator/geodesy/local_enu.h"
#include "estimator/spline/se3_spline.h"
#include "sensor_models/gnss/nmea_encoder.h"
#include "sensor_models/gnss/utc_time.h"
#include "sensor_models/random.h"
#include "sim/dataset_writer.h"
#include "sim/ray_caster.h"
#include "sim/dataset_pictures.h"
#include "sim/scene.h"

namespace galio {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Knot spacing of the ground-truth spline [s]: fine enough that the spline follows the
// chassis (error ~ a dt^2 / 6, micrometres), coarse enough to smooth contact chatter.
constexpr double kTruthKnotSpacing = 0.005;
// Standard gravity of the MuJoCo world (its default <option gravity="0 0 -9.81">).
constexpr double kGravity = 9.81;

Se3Spline FitTruth(const Trajectory& poses) {
  Se3Spline spline(poses.front().t, kTruthKnotSpacing);
  for (const StampedPose& p : poses) spline.Push(p.T_world_body);
  return spline;
}

// First multiple of 1/rate at or after t.
double FirstTick(double t, double rate) { return std::ceil(t * rate - 1e-9) / rate; }

Trajectory SampleTruth(const Se3Spline& spline, double rate) {
  Trajectory out;
  for (int64_t k = static_cast<int64_t>(std::ceil(spline.min_time() * rate - 1e-9));; ++k) {
    const double t = static_cast<double>(k) / rate;
    if (t > spline.max_time()) break;
    out.push_back({t, spline.Pose(t)});
  }
  return out;
}

// The truth plus a first-order Gauss-Markov error per axis: a GNSS/INS reference solution.
Trajectory ReferenceIns(const Se3Spline& spline, const ReferenceInsConfig& c, uint64_t seed) {
  std::mt19937_64 rng(StreamSeed(seed, "reference_ins"));
  std::normal_distribution<double> n01;
  const double dt = 1.0 / c.rate_hz;
  const double phi = std::exp(-dt / c.correlation_time_s);
  const double drive = std::sqrt(1.0 - phi * phi);
  const double att_sigma = c.attitude_sigma_deg * M_PI / 180.0;
  Eigen::Vector3d dp(n01(rng), n01(rng), n01(rng)), dr(n01(rng), n01(rng), n01(rng));
  dp *= c.position_sigma_m;
  dr *= att_sigma;
  Trajectory out;
  for (const StampedPose& truth : SampleTruth(spline, c.rate_hz)) {
    StampedPose p = truth;
    p.T_world_body.translation() += dp;
    p.T_world_body.linear() = ExpSO3(dr) * p.T_world_body.rotation();
    out.push_back(p);
    for (int i = 0; i < 3; ++i) {
      dp[i] = phi * dp[i] + c.position_sigma_m * drive * n01(rng);
      dr[i] = phi * dr[i] + att_sigma * drive * n01(rng);
    }
  }
  return out;
}

YAML::Node Vec(const Eigen::Vector3d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i) n.push_back(v[i]);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node PoseNode(const Eigen::Isometry3d& T) {
  YAML::Node n;
  n["translation"] = Vec(T.translation());
  const Eigen::Quaterniond q(T.rotation());
  YAML::Node qn(YAML::NodeType::Sequence);
  for (double c : {q.x(), q.y(), q.z(), q.w()}) qn.push_back(c);
  qn.SetStyle(YAML::EmitterStyle::Flow);
  n["quaternion_xyzw"] = qn;
  return n;
}

}  // namespace

Eigen::Isometry3d ExtrinsicsConfig::T_imu_lidar() const {
  const Eigen::Vector3d r = lidar_rpy_deg * M_PI / 180.0;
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
  auto report = [&](const std::string& stage, double f) {
    if (progress) progress(stage, std::min(1.0, std::max(0.0, f)));
  };

  // The writer checks the output folder before any work is done.
  DatasetWriter writer(request.out_dir, request.overwrite, request.kitti);
  const Scene scene = LoadScene(request.scene, request.seed);

  // 1. Drive the route; its smooth pose record is the ground truth.
  report("drive", 0);
  const Trajectory poses = DriveRoute(scene, config.vehicle, request.duration_s,
                                      kTruthKnotSpacing, [&](double f) { report("drive", 0.05 * f); });
  if (poses.size() < 8) throw std::runtime_error("the drive is too short to simulate sensors");
  const Se3Spline truth = FitTruth(poses);
  const auto t_driven = Clock::now();
  summary.wall_drive_s = Seconds(t_begin, t_driven);
  summary.simulated_s = truth.max_time();
  for (size_t i = 1; i < poses.size(); ++i) {
    summary.route_length_m +=
        (poses[i].T_world_body.translation() - poses[i - 1].T_world_body.translation()).norm();
  }

  // 2. IMU: specific force and angular rate from the spline's analytic derivatives.
  report("imu", 0.05);
  ImuModel imu(config.imu, request.seed);
  const Eigen::Vector3d gravity_world(0, 0, -kGravity);
  for (double t = FirstTick(truth.min_time(), config.imu.rate_hz); t <= truth.max_time();
       t = FirstTick(t + 0.5 / config.imu.rate_hz, config.imu.rate_hz)) {
    const Se3Spline::Kinematics k = truth.Evaluate(t);
    const Eigen::Matrix3d R_world_imu = k.T_world_body.rotation();
    const Eigen::Vector3d specific_force = R_world_imu.transpose() * (k.a_world - gravity_world);
    writer.AddImu(imu.Measure(t, k.omega_body, specific_force));
    ++summary.imu_samples;
  }

  // 3. GNSS at whole UTC seconds, from the antenna on the lever arm.
  report("gnss", 0.07);
  const RayCaster world(scene);
  const LocalEnu origin(scene.origin.latitude, scene.origin.longitude, scene.origin.altitude);
  GpsReceiverModel gps(config.gps, origin, start_unix, request.seed);
  const double gps_period = 1.0 / config.gps.rate_hz;
  const Eigen::Vector3d& lever_arm = config.extrinsics.gnss_lever_arm_m;
  for (double t = gps.NextEpochTime(truth.min_time()); t <= truth.max_time();
       t = gps.NextEpochTime(t + 0.5 * gps_period)) {
    const Se3Spline::Kinematics k = truth.Evaluate(t);
    const Eigen::Vector3d antenna = k.T_world_body * lever_arm;
    const Eigen::Vector3d antenna_velocity =
        k.v_world + k.T_world_body.rotation() * k.omega_body.cross(lever_arm);
    const GpsEpoch epoch = gps.Measure(t, antenna, antenna_velocity, world);
    writer.AddNmea(EncodeNmea(epoch, start_unix + t));
    ++summary.gnss_epochs;
    if (!epoch.valid) ++summary.gnss_invalid;
  }
  const auto t_sensors = Clock::now();
  summary.wall_sensors_s = Seconds(t_driven, t_sensors);

  // 4. LiDAR: every firing from the pose at its own time, so motion distortion is real.
  const Vlp16Model lidar(config.lidar, request.seed);
  const Eigen::Isometry3d T_imu_lidar = config.extrinsics.T_imu_lidar();
  const auto T_world_lidar = [&](double t) { return truth.Pose(t) * T_imu_lidar; };
  const double period = lidar.period_s();
  const int revolutions =
      static_cast<int>(std::floor((truth.max_time() - config.lidar_start_s) / period));
  const int picture_revolution = std::max(0, revolutions / 3);
  LidarScan picture;
  for (int k = 0; k < revolutions; ++k) {
    const double t_start = config.lidar_start_s + k * period;
    LidarScan scan = lidar.Scan(k, t_start, T_world_lidar, world, request.threads);
    writer.AddScan(k, scan);
    summary.points += static_cast<int64_t>(scan.points.size());
    if (k == picture_revolution) picture = std::move(scan);
    report("lidar", 0.1 + 0.85 * (k + 1) / std::max(1, revolutions));
  }
  summary.revolutions = revolutions;
  const auto t_lidar = Clock::now();
  summary.wall_lidar_s = Seconds(t_sensors, t_lidar);

  // 5. Truth, reference and pictures.
  const Trajectory truth_samples = SampleTruth(truth, config.ground_truth_rate_hz);
  writer.WriteGroundTruth(truth_samples);
  writer.WriteReferenceIns(ReferenceIns(truth, config.reference, request.seed));
  if (request.render) {
    report("render", 0.96);
    try {
      RenderDatasetPictures(scene, truth_samples, picture, writer.StagedPath("scene_top.png"),
                            writer.StagedPath("lidar_scan.png"));
    } catch (const std::exception& e) {
      // Pictures are for people; a machine without EGL still gets the dataset.
      summary.render_error = e.what();
    }
  }
  summary.wall_render_s = Seconds(t_lidar, Clock::now());

  // 6. meta.yaml last: it describes what was written.
  YAML::Node meta;
  meta["format"] = "galio-dataset-1";
  meta["scene"] = scene.name;
  meta["seed"] = request.seed;
  meta["start_time_utc"] = config.start_time_utc;
  meta["duration_s"] = summary.simulated_s;
  meta["route_length_m"] = summary.route_length_m;
  meta["gravity_mps2"] = kGravity;
  meta["origin"]["latitude"] = scene.origin.latitude;
  meta["origin"]["longitude"] = scene.origin.longitude;
  meta["origin"]["altitude"] = scene.origin.altitude;
  meta["frames"]["world"] = "local ENU at origin (x east, y north, z up) [m]";
  meta["frames"]["body"] = "IMU frame (x forward, y left, z up); ground_truth.tum is its pose";
  meta["frames"]["lidar"] = "VLP-16 frame (x forward, y left, z up)";
  meta["rates_hz"]["imu"] = config.imu.rate_hz;
  meta["rates_hz"]["lidar"] = 1.0 / period;
  meta["rates_hz"]["gnss"] = config.gps.rate_hz;
  meta["rates_hz"]["ground_truth"] = config.ground_truth_rate_hz;
  meta["rates_hz"]["reference_ins"] = config.reference.rate_hz;
  meta["extrinsics"]["T_imu_lidar"] = PoseNode(T_imu_lidar);
  meta["extrinsics"]["gnss_lever_arm_m"] = Vec(config.extrinsics.gnss_lever_arm_m);
  meta["counts"]["revolutions"] = summary.revolutions;
  meta["counts"]["points"] = summary.points;
  meta["counts"]["imu_samples"] = summary.imu_samples;
  meta["counts"]["gnss_epochs"] = summary.gnss_epochs;
  meta["counts"]["gnss_invalid"] = summary.gnss_invalid;
  SimConfig copy = config;
  meta["config"] = ParamsToYaml(ParamSet::Of(&copy));
  writer.WriteMeta(meta);
  writer.Commit();
  summary.wall_total_s = Seconds(t_begin, Clock::now());
  report("done", 1.0);
  return summary;
}

}  // namespace galio
