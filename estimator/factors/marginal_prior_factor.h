// What the sliding window keeps of the states that left it: a Gaussian on the oldest state
// (pose and speed-bias blocks) and the gravity tilt, linearised where they were when the
// state before was marginalised.
//
// With the tangent difference from the linearisation point
//   dx = [Minus(pose, pose_lin) (6: world dp, body dtheta), speed_bias - speed_bias_lin (9),
//         tilt - tilt_lin (2)],
// the residual (17) is r = J dx + r0, so 0.5 |r|^2 is the quadratic the Schur complement left:
// J^T J its information and J^T r0 its gradient at the linearisation point.
// Jacobian in the tangent: J diag(I3, Jr^-1(dtheta), I11), since
// Log(R_lin^T R Exp(d)) ~ dtheta + Jr^-1(dtheta) d.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace galio {

constexpr int kStateTangentSize = 15;  // [dp, dtheta, dv, dbg, dba]
constexpr int kPriorSize = 17;         // a state and the gravity tilt
using MatrixPd = Eigen::Matrix<double, kPriorSize, kPriorSize>;
using VectorPd = Eigen::Matrix<double, kPriorSize, 1>;

struct LinearPrior {
  double pose_lin[7] = {0, 0, 0, 0, 0, 0, 1};
  double speed_bias_lin[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  double tilt_lin[2] = {0, 0};
  MatrixPd J = MatrixPd::Zero();
  VectorPd r0 = VectorPd::Zero();

  // The world frame changed, x_new = T x_old, and with it gravity's tilt, by tilt_change (to
  // first order; re-levelling by Exp(-tilt) is tilt_change = -tilt): the linearisation point
  // moves with it, and the world-frame parts of the tangent (dp, dv) turn.
  void Transform(const Eigen::Isometry3d& T, const Eigen::Vector2d& tilt_change);
  MatrixPd Information() const { return J.transpose() * J; }
  // Process noise of variance q [rad^2] on each tilt component: the information becomes that
  // of the covariance plus q on the tilt block, (L^-1 + E q E^T)^-1 = L - L E (I/q + E^T L E)^-1
  // E^T L (Woodbury; L may be singular), with the prior's minimum kept where it was.
  void AddTiltNoise(double q);
};

class MarginalPriorFactor : public ceres::SizedCostFunction<kPriorSize, 7, 9, 2> {
 public:
  explicit MarginalPriorFactor(const LinearPrior& prior) : prior_(prior) {}
  static ceres::CostFunction* Create(const LinearPrior& prior) {
    return new MarginalPriorFactor(prior);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const LinearPrior prior_;
};

}  // namespace galio
