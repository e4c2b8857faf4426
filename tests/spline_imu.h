// Noise-free IMU readings along a spline trajectory, for tests that need exact IMU data.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "common/sensor_data.h"
#include "estimator/spline/se3_spline.h"

namespace galio::test {

// Readings at rate_hz over [t0, t1] under gravity g_world, with constant biases added: the
// gyro measures the body rate, the accelerometer the specific force (acceleration minus
// gravity) in the body frame.
inline std::vector<ImuSample> SynthesizeImu(const Se3Spline& s, double t0, double t1,
                                            const Eigen::Vector3d& g_world,
                                            const Eigen::Vector3d& bg, const Eigen::Vector3d& ba,
                                            double rate_hz = 400.0) {
  std::vector<ImuSample> out;
  const int n = static_cast<int>(std::round((t1 - t0) * rate_hz));
  for (int k = 0; k <= n; ++k) {
    const double t = t0 + k / rate_hz;
    const Se3Spline::Kinematics kin = s.Evaluate(t);
    ImuSample m;
    m.t = t;
    m.gyro = kin.omega_body + bg;
    m.accel = kin.T_world_body.rotation().transpose() * (kin.a_world - g_world) + ba;
    out.push_back(m);
  }
  return out;
}

// The readings without those strictly inside (gap_from, gap_to): a serial hiccup.
inline std::vector<ImuSample> WithGap(std::vector<ImuSample> readings, double gap_from,
                                      double gap_to) {
  readings.erase(std::remove_if(readings.begin(), readings.end(),
                                [&](const ImuSample& m) {
                                  return m.t > gap_from + 1e-9 && m.t < gap_to - 1e-9;
                                }),
                 readings.end());
  return readings;
}

}  // namespace galio::test
