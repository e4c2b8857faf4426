// Checks a cost function's analytic Jacobians (ambient, pose blocks of 7) against central
// differences through PoseManifold, block by block.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include <ceres/cost_function.h>

#include "estimator/factors/pose_manifold.h"

namespace galio::test {

inline void ExpectPoseJacobiansMatch(const ceres::CostFunction& f, std::vector<double*> poses) {
  const int m = f.num_residuals();
  const size_t n = poses.size();
  std::vector<double> r(m);
  std::vector<std::vector<double>> J(n, std::vector<double>(m * 7));
  std::vector<double*> jac(n);
  for (size_t b = 0; b < n; ++b) jac[b] = J[b].data();
  ASSERT_TRUE(f.Evaluate(poses.data(), r.data(), jac.data()));
  PoseManifold manifold;
  const double h = 1e-6;
  for (size_t b = 0; b < n; ++b) {
    const Eigen::MatrixXd J_ambient =
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor>>(J[b].data(), m, 7);
    const Eigen::MatrixXd J_tangent = J_ambient * PosePlusJacobian(poses[b]);
    for (int k = 0; k < 6; ++k) {
      double d[6] = {0, 0, 0, 0, 0, 0};
      double x0[7], xp[7], xm[7];
      std::copy(poses[b], poses[b] + 7, x0);
      d[k] = h;
      manifold.Plus(x0, d, xp);
      d[k] = -h;
      manifold.Plus(x0, d, xm);
      std::vector<double> rp(m), rm(m);
      std::copy(xp, xp + 7, poses[b]);
      f.Evaluate(poses.data(), rp.data(), nullptr);
      std::copy(xm, xm + 7, poses[b]);
      f.Evaluate(poses.data(), rm.data(), nullptr);
      std::copy(x0, x0 + 7, poses[b]);
      for (int i = 0; i < m; ++i) {
        EXPECT_NEAR(J_tangent(i, k), (rp[i] - rm[i]) / (2 * h),
                    1e-5 * (1 + std::abs(J_tangent(i, k))))
            << "block " << b << " residual " << i << " tangent " << k;
      }
    }
  }
}

}  // namespace galio::test
