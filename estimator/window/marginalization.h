// Marginalising the oldest state of the sliding window (Schur complement), so that what it
// knew about the next state and gravity (through the IMU factor between them, its LiDAR pose
// and the prior it carried) stays in the window as a LinearPrior, instead of a fixed pose and
// a prior re-centred on the latest estimate at every step (which lets the biases ratchet away
// wherever the LiDAR says little, as in the open harbor).
//
// Usage: Add() every factor that touches the state to drop, with each parameter block mapped
// to its place in the joint tangent, then Marginalize(). The joint tangent is
//   [dropped state (15) | kept state (15) | gravity tilt (2)],
// a state's being [dp, dtheta, dv, dbg, dba] (PoseManifold for the pose block, plain
// differences for the speed-bias and tilt blocks).
#pragma once

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <Eigen/Core>
#include <vector>

#include "estimator/factors/marginal_prior_factor.h"

namespace galio {

class Marginalizer {
 public:
  enum class Slot { kDropPose, kDropSpeedBias, kKeepPose, kKeepSpeedBias, kTilt };
  struct Block {
    const double* values;
    Slot slot;
  };

  // Linearises f (with its robust loss, or nullptr) at the blocks' current values and adds
  // its J^T J and J^T r. Returns false when the cost function fails to evaluate.
  bool Add(const ceres::CostFunction& f, const ceres::LossFunction* loss,
           const std::vector<Block>& blocks);

  // The prior on the kept state and the tilt that the added factors leave once the dropped
  // state is eliminated, linearised at the given blocks (those the factors were evaluated at).
  LinearPrior Marginalize(const double* pose_keep, const double* speed_bias_keep,
                          const double* tilt) const;

 private:
  static constexpr int kN = kStateTangentSize + kPriorSize;
  Eigen::Matrix<double, kN, kN> H_ = Eigen::Matrix<double, kN, kN>::Zero();
  Eigen::Matrix<double, kN, 1> b_ = Eigen::Matrix<double, kN, 1>::Zero();
};

}  // namespace galio
