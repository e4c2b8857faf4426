#include "sensor_models/vlp16_model.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "estimator/common/params.h"
#include "sensor_models/random.h"

namespace galio {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

// Per-ray randomness comes from the ray's key (which also goes to the RayQuery, e.g. for
// foliage pass-through) mixed with one constant per use, so the streams are independent.
constexpr uint64_t kNoiseSalt = 0x8ebc6af09c88c6e3ULL;
constexpr uint64_t kDropoutSalt = 0x589965cc75374cc3ULL;

// Two independent standard normals from one key by Marsaglia's polar method: a point drawn
// uniformly in the unit disc (the two 32-bit halves of a hash, redrawn from the next hash in the
// 21 % of cases that fall outside) gives both with one log and no trigonometry. One pair per
// ray serves the range and the intensity noise.
struct NormalPair {
  double a, b;
};
inline NormalPair HashNormalPair(uint64_t key) {
  constexpr double kScale = 1.0 / 2147483648.0;  // 2^-31: 32-bit halves to (-1, 1)
  for (uint64_t attempt = 0;; ++attempt) {
    const uint64_t bits = Mix64(key + attempt * 0x9e3779b97f4a7c15ULL);
    const double x = (static_cast<double>(bits >> 32) + 0.5) * kScale - 1.0;
    const double y = (static_cast<double>(bits & 0xffffffffULL) + 0.5) * kScale - 1.0;
    const double r2 = x * x + y * y;
    if (r2 < 1.0) {
      const double f = std::sqrt(-2.0 * std::log(r2) / r2);
      return {x * f, y * f};
    }
  }
}

void CheckRange(const char* name, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) {
    throw ConfigError(std::string("lidar.") + name + " = " + std::to_string(value) +
                      " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

void CheckConfig(const Vlp16Config& c) {
  CheckRange("rpm", c.rpm, 300, 1200);
  CheckRange("range_min_m", c.range_min_m, 0, 10);
  CheckRange("range_max_m", c.range_max_m, 1, 200);
  CheckRange("range_noise_m", c.range_noise_m, 0, 1);
  CheckRange("dropout_probability", c.dropout_probability, 0, 1);
  CheckRange("max_incidence_deg", c.max_incidence_deg, 0, 90);
  CheckRange("reflectivity_scale", c.reflectivity_scale, 0, 10);
  CheckRange("intensity_noise", c.intensity_noise, 0, 50);
  CheckRange("start_azimuth_deg", c.start_azimuth_deg, 0, 360);
  if (c.range_min_m >= c.range_max_m) {
    throw ConfigError("lidar.range_min_m must be below lidar.range_max_m");
  }
}

// Elevation of laser k in firing order: -15, +1, -13, +3, ..., -1, +15 [deg].
double LaserElevationDeg(int k) { return k % 2 == 0 ? -15.0 + k : static_cast<double>(k); }

}  // namespace

double MaterialReflectivity(Material m) {
  // Diffuse reflectance at 903 nm in percent, plausible mid values of published LiDAR
  // reflectance measurements; they set intensity only, not whether a ray returns.
  switch (m) {
    case Material::kAsphalt:
      return 10;  // dark, worn asphalt 5..15 %
    case Material::kConcrete:
      return 35;  // grey concrete, render 25..45 %
    case Material::kMetal:
      return 25;  // bare steel is mostly specular: little diffuse light
    case Material::kGlass:
      return 8;  // transmits or mirrors most light away
    case Material::kFoliage:
      return 45;  // leaves are bright in the near infrared
    case Material::kBark:
      return 30;
    case Material::kWater:
      return 0;  // never returns (absorbed or mirrored away)
    case Material::kVehicle:
      return 30;  // painted metal, colour matters little at 903 nm
    case Material::kPaint:
      return 70;  // white road markings
    case Material::kRetroReflector:
      return 200;  // signs, plates: VLP-16 scale 101..255
    case Material::kCount:
      break;
  }
  return 0;
}

Vlp16Model::Vlp16Model(const Vlp16Config& config, uint64_t seed)
    : config_(config), seed_(StreamSeed(seed, "lidar")) {
  CheckConfig(config_);
  period_s_ = 60.0 / config_.rpm;
  // The small epsilon keeps an exact fit (none occurs in 300..1200 rpm) from losing a sequence.
  sequences_ = static_cast<int>(std::floor(period_s_ / kSequenceInterval_s + 1e-9));
  azimuth_rate_rad_s_ = 2.0 * kPi / period_s_;
  cos_max_incidence_ = std::cos(config_.max_incidence_deg * kDegToRad);

  for (int k = 0; k < kLasers; ++k) {
    Laser& l = lasers_[k];
    l.elevation_deg = LaserElevationDeg(k);
    l.cos_w = std::cos(l.elevation_deg * kDegToRad);
    l.sin_w = std::sin(l.elevation_deg * kDegToRad);
    l.height_m = -0.0112 * l.elevation_deg / 15.0;  // +11.2 mm at -15 deg, -11.2 mm at +15 deg
    const double offset_s = k * kFiringInterval_s;
    l.cos_da = std::cos(azimuth_rate_rad_s_ * offset_s);
    l.sin_da = std::sin(azimuth_rate_rad_s_ * offset_s);
    l.fraction = offset_s / kSequenceInterval_s;
    l.ring = static_cast<uint16_t>(RingOfLaser(k));
  }
  for (int m = 0; m < static_cast<int>(Material::kCount); ++m) {
    const double r = MaterialReflectivity(static_cast<Material>(m));
    // Scaling moves diffuse surfaces within 0..100; retro-reflectors keep their class.
    reflectivity_[m] =
        static_cast<float>(r > 100 ? r : std::min(100.0, r * config_.reflectivity_scale));
  }
}

LidarScan Vlp16Model::Scan(int64_t revolution, double t_start,
                           const std::function<Eigen::Isometry3d(double t)>& T_world_lidar,
                           const RayQuery& world, int num_threads) const {
  if (num_threads < 1) {
    throw std::runtime_error("Vlp16Model::Scan: num_threads must be >= 1, got " +
                             std::to_string(num_threads));
  }
  LidarScan scan;
  scan.t_start = t_start;
  scan.t_end = t_start + (sequences_ - 1) * kSequenceInterval_s + (kLasers - 1) * kFiringInterval_s;
  const int threads = std::min(num_threads, sequences_);
  if (threads == 1) {
    scan.points.reserve(static_cast<size_t>(sequences_) * kLasers);
    ScanSequences(revolution, t_start, 0, sequences_, T_world_lidar, world, &scan.points);
    return scan;
  }

  // Contiguous blocks of sequences, one per thread, joined in order: the output is the same
  // as the single-threaded one because every ray depends only on its own key.
  std::vector<std::vector<LidarPoint>> parts(threads);
  std::vector<std::exception_ptr> errors(threads);
  std::vector<std::thread> workers;
  workers.reserve(threads);
  for (int i = 0; i < threads; ++i) {
    const int first = static_cast<int>(static_cast<int64_t>(sequences_) * i / threads);
    const int last = static_cast<int>(static_cast<int64_t>(sequences_) * (i + 1) / threads);
    workers.emplace_back([&, i, first, last] {
      try {
        parts[i].reserve(static_cast<size_t>(last - first) * kLasers);
        ScanSequences(revolution, t_start, first, last, T_world_lidar, world, &parts[i]);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    });
  }
  for (auto& w : workers) w.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  size_t total = 0;
  for (const auto& p : parts) total += p.size();
  scan.points.reserve(total);
  for (const auto& p : parts) scan.points.insert(scan.points.end(), p.begin(), p.end());
  return scan;
}

void Vlp16Model::ScanSequences(int64_t revolution, double t_start, int first, int last,
                               const std::function<Eigen::Isometry3d(double t)>& T_world_lidar,
                               const RayQuery& world, std::vector<LidarPoint>* points) const {
  Eigen::Vector3d origins[kLasers];
  Eigen::Vector3f directions[kLasers];
  Eigen::Vector3d local_directions[kLasers];
  uint64_t keys[kLasers];
  RayHit hits[kLasers];

  const uint64_t revolution_key = HashCombine(seed_, static_cast<uint64_t>(revolution));
  const double start_azimuth = config_.start_azimuth_deg * kDegToRad;
  const float tmax = static_cast<float>(config_.range_max_m);
  const double sigma_range = config_.range_noise_m;
  const double sigma_intensity = config_.intensity_noise;
  const double dropout = config_.dropout_probability;
  const bool noisy = sigma_range > 0 || sigma_intensity > 0;

  // The pose at each sequence boundary serves as the end of one sequence and the start of the
  // next, so the (possibly expensive) trajectory is evaluated once per sequence. Boundary s is
  // always computed by the same expression, so a block of sequences starting at s sees bit for
  // bit the pose the block ending there saw: the thread count cannot change the result.
  const auto boundary_time = [&](int s) { return t_start + s * kSequenceInterval_s; };
  const Eigen::Isometry3d T_begin = T_world_lidar(boundary_time(first));
  Eigen::Matrix3d R0 = T_begin.linear();
  Eigen::Vector3d p0 = T_begin.translation();

  for (int s = first; s < last; ++s) {
    const double t_seq = s * kSequenceInterval_s;  // since the revolution's first firing
    const Eigen::Isometry3d T_end = T_world_lidar(boundary_time(s + 1));
    const Eigen::Matrix3d R1 = T_end.linear();
    const Eigen::Vector3d p1 = T_end.translation();
    // Pose at fraction f of the sequence: p0 + f dp and the blend R0 + f dR. Over 55 us the
    // blend leaves the geodesic by at most theta^2 / 8 (theta = rotation over the sequence:
    // 1.5e-9 at 2 rad/s), far below the float precision of the output.
    const Eigen::Matrix3d dR = R1 - R0;
    const Eigen::Vector3d dp = p1 - p0;
    const double azimuth = start_azimuth + azimuth_rate_rad_s_ * t_seq;
    const double cos_a = std::cos(azimuth), sin_a = std::sin(azimuth);
    const uint64_t sequence_key = HashCombine(revolution_key, static_cast<uint64_t>(s));

    // Each laser's ray from the pose at its own firing time.
    for (int k = 0; k < kLasers; ++k) {
      const Laser& l = lasers_[k];
      const double ca = cos_a * l.cos_da - sin_a * l.sin_da;  // cos(azimuth + advance)
      const double sa = sin_a * l.cos_da + cos_a * l.sin_da;
      const Eigen::Vector3d d(l.cos_w * ca, -l.cos_w * sa, l.sin_w);
      local_directions[k] = d;
      const double f = l.fraction;
      origins[k] = p0 + f * dp + l.height_m * (R0.col(2) + f * dR.col(2));
      directions[k] = (R0 * d + f * (dR * d)).cast<float>();
      keys[k] = HashCombine(sequence_key, static_cast<uint64_t>(k));
    }
    // One time for the 16 rays (moving objects): the middle firing, 17 us from either end.
    world.Cast(origins, directions, kLasers, t_start + t_seq + 7.5 * kFiringInterval_s, tmax, keys,
               hits);

    for (int k = 0; k < kLasers; ++k) {
      const RayHit& hit = hits[k];
      if (!hit.hit || hit.material == Material::kWater) continue;
      const double cos_incidence = std::abs(static_cast<double>(hit.normal.dot(directions[k])));
      if (cos_incidence < cos_max_incidence_) continue;
      if (dropout > 0 && HashUniform(keys[k] ^ kDropoutSalt) < dropout) continue;
      const NormalPair noise = noisy ? HashNormalPair(keys[k] ^ kNoiseSalt) : NormalPair{0, 0};
      const double range = hit.range + sigma_range * noise.a;
      if (range < config_.range_min_m || range > config_.range_max_m) continue;

      // Reflectivity byte: diffuse surfaces fall off with cos(incidence) (Lambert), retro-
      // reflectors stay in their 101..255 class.
      const double reflectivity = reflectivity_[static_cast<size_t>(hit.material)];
      double intensity, lo, hi;
      if (reflectivity > 100) {
        intensity = 101.0 + (reflectivity - 101.0) * cos_incidence;
        lo = 101;
        hi = 255;
      } else {
        intensity = reflectivity * cos_incidence;
        lo = 0;
        hi = 100;
      }
      intensity = std::clamp(intensity + sigma_intensity * noise.b, lo, hi);

      const Laser& l = lasers_[k];
      const Eigen::Vector3d& d = local_directions[k];
      LidarPoint p;
      p.x = static_cast<float>(range * d.x());
      p.y = static_cast<float>(range * d.y());
      p.z = static_cast<float>(l.height_m + range * d.z());
      p.intensity = static_cast<float>(static_cast<int>(intensity + 0.5));  // >= 0: rounds
      p.ring = l.ring;
      p.time = static_cast<float>(t_seq + k * kFiringInterval_s);
      points->push_back(p);
    }
    R0 = R1;
    p0 = p1;
  }
}

}  // namespace galio
