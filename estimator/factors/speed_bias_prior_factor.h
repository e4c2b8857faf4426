// A Gaussian prior on a speed-bias block [v_world, gyro_bias, accel_bias]: what the sliding
// window keeps of a state's velocity and biases as it becomes the window's anchor.
// Residual (9): r = diag(1/sigma) (x - x0); linear, so the Jacobian is diag(1/sigma).
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

namespace galio {

class SpeedBiasPriorFactor : public ceres::SizedCostFunction<9, 9> {
 public:
  using Vector9d = Eigen::Matrix<double, 9, 1>;
  SpeedBiasPriorFactor(const Vector9d& mean, const Vector9d& sigma)
      : mean_(mean), inv_sigma_(sigma.cwiseInverse()) {}

  static ceres::CostFunction* Create(const Vector9d& mean, const Vector9d& sigma) {
    return new SpeedBiasPriorFactor(mean, sigma);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Vector9d> x(parameters[0]);
    Eigen::Map<Vector9d> r(residuals);
    r = inv_sigma_.cwiseProduct(x - mean_);
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 9, 9, Eigen::RowMajor>> J(jacobians[0]);
      J = inv_sigma_.asDiagonal();
    }
    return true;
  }

 private:
  const Vector9d mean_;
  const Vector9d inv_sigma_;
};

}  // namespace galio
