#include "sim/sensor_streams.h"

#include <cmath>

#include "common/stop_request.h"
#include "common/units.h"
#include "sensor_models/gnss/nmea_encoder.h"

namespace galio {
namespace {

// First multiple of 1/rate at or after t.
double FirstTick(double t, double rate) { return std::ceil(t * rate - 1e-9) / rate; }

}  // namespace

ImuStream::ImuStream(const ImuConfig& config, uint64_t seed)
    : model_(config, seed), rate_hz_(config.rate_hz) {}

namespace {

bool Reaches(const Se3Spline& truth, bool complete, double t) {
  return complete ? t <= truth.max_time() : t < truth.max_time();
}

}  // namespace

void ImuStream::EmitUntil(const Se3Spline& truth, bool complete, std::vector<ImuSample>* out) {
  if (truth.size() < 4) return;
  if (!next_t_) next_t_ = FirstTick(truth.min_time(), rate_hz_);
  // Specific force and angular rate from the spline's analytic derivatives.
  const Eigen::Vector3d gravity_world(0, 0, -kWorldGravity);
  for (double& t = *next_t_; Reaches(truth, complete, t);
       t = FirstTick(t + 0.5 / rate_hz_, rate_hz_)) {
    ThrowIfStopRequested();
    const Se3Spline::Kinematics k = truth.Evaluate(t);
    const Eigen::Matrix3d R_world_imu = k.T_world_body.rotation();
    const Eigen::Vector3d specific_force = R_world_imu.transpose() * (k.a_world - gravity_world);
    out->push_back(model_.Measure(t, k.omega_body, specific_force));
  }
}

GnssStream::GnssStream(const GpsConfig& config, const LocalEnu& origin, double start_unix,
                       uint64_t seed, const Eigen::Vector3d& lever_arm_m)
    : model_(config, origin, start_unix, seed),
      start_unix_(start_unix),
      period_s_(1.0 / config.rate_hz),
      lever_arm_m_(lever_arm_m) {}

void GnssStream::EmitUntil(const Se3Spline& truth, bool complete, const RayQuery& world,
                           std::vector<GnssEpochRecord>* out) {
  if (truth.size() < 4) return;
  if (!next_t_) next_t_ = model_.NextEpochTime(truth.min_time());
  for (double& t = *next_t_; Reaches(truth, complete, t);
       t = model_.NextEpochTime(t + 0.5 * period_s_)) {
    ThrowIfStopRequested();
    const Se3Spline::Kinematics k = truth.Evaluate(t);
    const Eigen::Vector3d antenna = k.T_world_body * lever_arm_m_;
    const Eigen::Vector3d antenna_velocity =
        k.v_world + k.T_world_body.rotation() * k.omega_body.cross(lever_arm_m_);
    GpsEpoch epoch = model_.Measure(t, antenna, antenna_velocity, world);
    if (fault_ && !fault_(&epoch)) continue;
    GnssEpochRecord r;
    r.t = t;
    r.sentences = EncodeNmea(epoch, start_unix_ + t);
    r.valid = epoch.valid;
    r.antenna_fix_enu = epoch.antenna_fix_enu;
    r.antenna_true_enu = epoch.antenna_true_enu;
    for (const SatObs& sat : epoch.sats) {
      r.satellites_used += sat.used;
      r.satellites_nlos += sat.used && sat.nlos;
    }
    out->push_back(std::move(r));
  }
}

}  // namespace galio
