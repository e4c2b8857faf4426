// The non-holonomic constraint of a ground vehicle: its rear axle does not slide sideways.
//
// A car's wheels roll and do not skid at the speeds a survey drive goes, so the velocity of
// the rear axle's centre (the point the vehicle turns about) has no component along the
// body's lateral axis. Land-vehicle navigation has used this since the first odometer-free
// INS: where the LiDAR sees only the road (the open harbor) it stops the sideways drift that
// a few centi-g of accelerometer bias error would otherwise build within seconds.
//
// With l the axle in the IMU frame and w the gyro reading at the state's time:
//   v_axle (body) = R^T v + (w - bg) x l,     r = (e_y . v_axle) / sigma.
// Jacobians (R Exp(d) perturbation, (R Exp(d))^T v ~ R^T v + [R^T v]x d, and
// (w - bg) x l = -[l]x (w - bg)):
//   d r / d theta = e_y^T [R^T v]x / sigma,  d r / d v = e_y^T R^T / sigma,
//   d r / d bg = e_y^T [l]x / sigma.
// Measured on the simulator's vehicle: the axle's lateral speed is 4-6 mm/s rms, 3 cm/s at
// most; at the IMU (1.35 m ahead of the axle) it reaches 0.7 m/s in turns, hence the axle.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

namespace galio {

class LateralVelocityFactor : public ceres::SizedCostFunction<1, 7, 9> {
 public:
  LateralVelocityFactor(const Eigen::Vector3d& axle_in_imu, const Eigen::Vector3d& gyro,
                        double sigma_mps)
      : axle_(axle_in_imu), gyro_(gyro), inv_sigma_(1.0 / sigma_mps) {}
  static ceres::CostFunction* Create(const Eigen::Vector3d& axle_in_imu,
                                     const Eigen::Vector3d& gyro, double sigma_mps) {
    return new LateralVelocityFactor(axle_in_imu, gyro, sigma_mps);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const Eigen::Vector3d axle_;  // [m], IMU frame
  const Eigen::Vector3d gyro_;  // [rad/s], the raw reading (bias in the speed-bias block)
  const double inv_sigma_;      // [1/(m/s)]
};

}  // namespace galio
