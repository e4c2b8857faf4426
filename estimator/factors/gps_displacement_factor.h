// The receiver's Doppler velocity as a constraint on how far the antenna moved between two
// fixes. A low-cost receiver's positions wander by metres over minutes, but its velocity
// comes from the carriers' Doppler shifts and is good to a few cm/s at any time, so the
// distance driven between two fixes a second apart is known to about a decimetre: what keeps
// the trajectory's speed right where the LiDAR cannot see along the road.
//
// Horizontal only (course and speed over ground). With antenna lever arms l_a, l_b in the two
// IMU frames and the measured displacement d (east, north) = (v_a + v_b) / 2 (t_b - t_a):
//   residual (2) r = S [(p_b + R_b l_b) - (p_a + R_a l_a) - d]_{east, north}
// Jacobians in the PoseManifold tangent [dp (world), dtheta (body)]:
//   dr/d(dp_a) = -S P, dr/d(dtheta_a) = S P R_a [l_a]x, and the negatives of these for b,
// with P = [I2 0] the horizontal rows.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

namespace galio {

class GpsDisplacementFactor : public ceres::SizedCostFunction<2, 7, 7> {
 public:
  // d_world: measured horizontal displacement of the antenna from a to b [m]; sqrt_info: its
  // square-root information [1/m].
  GpsDisplacementFactor(const Eigen::Vector2d& d_world, const Eigen::Vector3d& lever_arm_a,
                        const Eigen::Vector3d& lever_arm_b, const Eigen::Matrix2d& sqrt_info)
      : d_world_(d_world), lever_a_(lever_arm_a), lever_b_(lever_arm_b), sqrt_info_(sqrt_info) {}

  static ceres::CostFunction* Create(const Eigen::Vector2d& d_world,
                                     const Eigen::Vector3d& lever_arm_a,
                                     const Eigen::Vector3d& lever_arm_b,
                                     const Eigen::Matrix2d& sqrt_info) {
    return new GpsDisplacementFactor(d_world, lever_arm_a, lever_arm_b, sqrt_info);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const Eigen::Vector2d d_world_;
  const Eigen::Vector3d lever_a_, lever_b_;
  const Eigen::Matrix2d sqrt_info_;
};

}  // namespace galio
