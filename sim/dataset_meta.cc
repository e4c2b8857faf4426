#include "sim/dataset_meta.h"

#include <cmath>
#include <random>

#include "common/units.h"
#include "drivers/files/params_yaml.h"
#include "estimator/geometry/so3.h"
#include "sensor_models/random.h"
#include "sim/session.h"

namespace galio {
namespace {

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

Trajectory SampleTruth(const Se3Spline& spline, double rate_hz) {
  Trajectory out;
  for (int64_t k = static_cast<int64_t>(std::ceil(spline.min_time() * rate_hz - 1e-9));; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    if (t > spline.max_time()) break;
    out.push_back({t, spline.Pose(t)});
  }
  return out;
}

Trajectory ReferenceIns(const Se3Spline& spline, const ReferenceInsConfig& c, uint64_t seed) {
  std::mt19937_64 rng(StreamSeed(seed, "reference_ins"));
  std::normal_distribution<double> n01;
  const double dt = 1.0 / c.rate_hz;
  const double phi = std::exp(-dt / c.correlation_time_s);
  const double drive = std::sqrt(1.0 - phi * phi);
  const double att_sigma = DegToRad(c.attitude_sigma_deg);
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

YAML::Node DatasetMeta(const DatasetMetaSource& s, const SimulationSummary& summary) {
  const SimConfig& config = s.config;
  YAML::Node meta;
  meta["format"] = "galio-dataset-1";
  meta["scene"] = s.scene.name;
  meta["seed"] = s.seed;
  meta["start_time_utc"] = config.start_time_utc;
  meta["duration_s"] = summary.simulated_s;
  meta["route_length_m"] = summary.route_length_m;
  meta["gravity_mps2"] = kWorldGravity;
  meta["origin"]["latitude"] = s.scene.origin.latitude;
  meta["origin"]["longitude"] = s.scene.origin.longitude;
  meta["origin"]["altitude"] = s.scene.origin.altitude;
  const SessionConfig& session = config.session;
  if (session.scene_seed > 0 || session.route_start_m > 0 || session.shuffle_traffic) {
    // A session of a shared world: which world, where the drive began, and the road's height
    // there (the estimator's start height, as a surveyed start would give it).
    meta["session"]["scene_seed"] = SceneSeed(session, s.seed);
    meta["session"]["route_start_m"] = session.route_start_m;
    meta["session"]["shuffle_traffic"] = session.shuffle_traffic;
    const Eigen::Vector2d start = s.scene.route.waypoints.front();
    meta["origin"]["start_road_height_m"] = s.scene.terrain.Height(start.x(), start.y());
  }
  meta["frames"]["world"] = "local ENU at origin (x east, y north, z up) [m]";
  meta["frames"]["body"] = "IMU frame (x forward, y left, z up); ground_truth.tum is its pose";
  meta["frames"]["lidar"] = "VLP-16 frame (x forward, y left, z up)";
  meta["rates_hz"]["imu"] = config.imu.rate_hz;
  meta["rates_hz"]["lidar"] = 1.0 / s.lidar_period_s;
  meta["rates_hz"]["gnss"] = config.gps.rate_hz;
  meta["rates_hz"]["ground_truth"] = config.ground_truth_rate_hz;
  meta["rates_hz"]["reference_ins"] = config.reference.rate_hz;
  meta["extrinsics"]["T_imu_lidar"] = PoseNode(s.T_imu_lidar);
  meta["extrinsics"]["gnss_lever_arm_m"] = Vec(config.extrinsics.gnss_lever_arm_m);
  if (s.device_streams) meta["device_streams"] = s.device_streams_section;
  meta["counts"]["revolutions"] = summary.revolutions;
  meta["counts"]["points"] = summary.points;
  meta["counts"]["imu_samples"] = summary.imu_samples;
  meta["counts"]["gnss_epochs"] = summary.gnss_epochs;
  meta["counts"]["gnss_invalid"] = summary.gnss_invalid;
  if (summary.gnss_error.fixes > 0) {
    // What the fixes' error was, horizontally against the true antenna (fix_error_stats.h).
    YAML::Node e = meta["gnss_error_m"];
    e["cep"] = summary.gnss_error.cep_m;
    e["p95"] = summary.gnss_error.p95_m;
    e["max"] = summary.gnss_error.max_m;
    e["offset_east"] = summary.gnss_error.offset_en_m.x();
    e["offset_north"] = summary.gnss_error.offset_en_m.y();
    e["offset"] = summary.gnss_error.offset_en_m.norm();
  }
  SimConfig copy = config;
  meta["config"] = ParamsToYaml(ParamSet::Of(&copy));
  return meta;
}

}  // namespace galio
