#include "sim/device_faults.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/units.h"
#include "sensor_models/random.h"
#include "sensor_models/vlp16_model.h"

namespace galio {
namespace {

constexpr std::pair<DeviceFaultKind, const char*> kNames[] = {
    {DeviceFaultKind::kGpsOutage, "gps_outage"},
    {DeviceFaultKind::kGpsJump, "gps_jump"},
    {DeviceFaultKind::kGpsRamp, "gps_ramp"},
    {DeviceFaultKind::kGpsNoFix, "gps_no_fix"},
    {DeviceFaultKind::kLidarBlackout, "lidar_blackout"},
    {DeviceFaultKind::kLidarPacketLoss, "lidar_packet_loss"},
    {DeviceFaultKind::kImuGap, "imu_gap"},
    {DeviceFaultKind::kImuBiasStep, "imu_bias_step"},
};

// A VLP-16 data packet holds 12 blocks of 2 firing sequences.
constexpr int kSequencesPerPacket = 24;

Eigen::Vector3d Along(double bearing_deg, double metres) {
  const double b = DegToRad(bearing_deg);
  return metres * Eigen::Vector3d(std::sin(b), std::cos(b), 0.0);
}

}  // namespace

bool DeviceFault::Active(double t) const {
  if (kind == DeviceFaultKind::kImuBiasStep && duration_s <= 0) return t >= t0_s;
  return t >= t0_s && t < t0_s + duration_s;
}

bool DeviceFault::IsGps() const {
  return kind == DeviceFaultKind::kGpsOutage || kind == DeviceFaultKind::kGpsJump ||
         kind == DeviceFaultKind::kGpsRamp || kind == DeviceFaultKind::kGpsNoFix;
}

bool DeviceFault::IsLidar() const {
  return kind == DeviceFaultKind::kLidarBlackout || kind == DeviceFaultKind::kLidarPacketLoss;
}

bool DeviceFault::IsImu() const {
  return kind == DeviceFaultKind::kImuGap || kind == DeviceFaultKind::kImuBiasStep;
}

std::string DeviceFaultName(DeviceFaultKind kind) {
  for (const auto& [k, name] : kNames) {
    if (k == kind) return name;
  }
  return "?";
}

bool DeviceFaultFromName(const std::string& name, DeviceFaultKind* kind) {
  for (const auto& [k, n] : kNames) {
    if (name == n) {
      *kind = k;
      return true;
    }
  }
  return false;
}

DeviceFaults::DeviceFaults(std::vector<DeviceFault> faults, uint64_t seed)
    : faults_(std::move(faults)), seed_(seed) {}

bool DeviceFaults::ApplyGnss(const LocalEnu& origin, GpsEpoch* epoch) const {
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  for (const DeviceFault& f : faults_) {
    if (!f.IsGps() || !f.Active(epoch->t)) continue;
    switch (f.kind) {
      case DeviceFaultKind::kGpsOutage:
        return false;
      case DeviceFaultKind::kGpsNoFix:
        epoch->valid = false;
        epoch->fix.quality = 0;
        break;
      case DeviceFaultKind::kGpsJump:
        shift += Along(f.bearing_deg, f.jump_m);
        break;
      case DeviceFaultKind::kGpsRamp:
        shift += Along(f.bearing_deg, std::min(f.ramp_max_m, f.ramp_mps * (epoch->t - f.t0_s)));
        break;
      default:
        break;
    }
  }
  if (epoch->valid && shift.squaredNorm() > 0) {
    epoch->antenna_fix_enu += shift;
    const Eigen::Vector3d lla = origin.ToGeodetic(epoch->antenna_fix_enu);
    epoch->fix.latitude = lla.x();
    epoch->fix.longitude = lla.y();
  }
  return true;
}

bool DeviceFaults::ApplyImu(ImuSample* sample) const {
  for (const DeviceFault& f : faults_) {
    if (!f.IsImu() || !f.Active(sample->t)) continue;
    if (f.kind == DeviceFaultKind::kImuGap) return false;
    sample->gyro += DegToRad(f.gyro_step_dps);
    sample->accel += f.accel_step_mps2;
  }
  return true;
}

bool DeviceFaults::ApplyLidar(int64_t revolution, LidarScan* scan) const {
  for (const DeviceFault& f : faults_) {
    if (!f.IsLidar() || !f.Active(scan->t_start)) continue;
    if (f.kind == DeviceFaultKind::kLidarBlackout) return false;
    // Packet p of the revolution lost or not: keyed by the seed, the revolution and p, so
    // the same packets are lost on any machine.
    const uint64_t key = HashCombine(StreamSeed(seed_, "lidar_packet_loss"), revolution);
    const double packet_s = kSequencesPerPacket * Vlp16Model::kSequenceInterval_s;
    const auto lost = [&](const LidarPoint& p) {
      // A packet's first firing lies on its boundary; the float time may round to just
      // below it, while its last firing lies 20 us before the next boundary: 1 us of slack.
      const double packet_f = std::floor((static_cast<double>(p.time) + 1e-6) / packet_s);
      const uint64_t packet = static_cast<uint64_t>(std::max(0.0, packet_f));
      const double u = static_cast<double>(HashCombine(key, packet) >> 11) * 0x1.0p-53;
      return u < f.loss_probability;
    };
    scan->points.erase(std::remove_if(scan->points.begin(), scan->points.end(), lost),
                       scan->points.end());
  }
  return true;
}

}  // namespace galio
