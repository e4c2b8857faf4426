#include "sensor_models/gnss/position_solver.h"

#include <Eigen/Dense>
#include <cmath>

namespace galio {
namespace {

struct WlsResult {
  bool converged = false;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  double b = 0;
  Eigen::MatrixXd H;      // rows: d(pseudorange)/d(x, b) at the solution
  Eigen::VectorXd resid;  // measured minus predicted [m]
  Eigen::Matrix4d N_inv;  // (H^T W H)^-1
};

// Gauss-Newton on rho_i = |s_i - x| + b for the satellites with used[i].
WlsResult Wls(const std::vector<Pseudorange>& pr, const std::vector<bool>& used,
              const Eigen::Vector3d& x0, const PositionSolverOptions& o) {
  std::vector<int> idx;
  for (size_t i = 0; i < pr.size(); ++i) {
    if (used[i]) idx.push_back(static_cast<int>(i));
  }
  const int n = static_cast<int>(idx.size());
  WlsResult r;
  r.x = x0;
  r.H.resize(n, 4);
  r.resid.resize(n);
  Eigen::VectorXd w(n);
  for (int k = 0; k < n; ++k) w[k] = 1.0 / (pr[idx[k]].sigma_m * pr[idx[k]].sigma_m);
  // One extra pass after convergence so H and the residuals belong to the final estimate.
  for (int it = 0; it <= o.max_iterations; ++it) {
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d los = pr[idx[k]].satellite_ecef - r.x;
      const double range = los.norm();
      r.H.row(k) << -los.transpose() / range, 1.0;
      r.resid[k] = pr[idx[k]].range_m - (range + r.b);
    }
    if (r.converged) break;
    const Eigen::Matrix4d N = r.H.transpose() * w.asDiagonal() * r.H;
    Eigen::FullPivLU<Eigen::Matrix4d> lu(N);
    if (lu.rank() < 4 || lu.rcond() < 1e-12) return r;
    const Eigen::Vector4d dx = lu.solve(r.H.transpose() * w.asDiagonal() * r.resid);
    r.x += dx.head<3>();
    r.b += dx[3];
    if (!dx.allFinite()) return r;
    if (dx.head<3>().norm() < o.convergence_m) {
      r.converged = true;
      r.N_inv = lu.inverse();
    }
  }
  return r;
}

void Dop(const std::vector<Pseudorange>& pr, const std::vector<bool>& used,
         const Eigen::Vector3d& x, const Eigen::Matrix3d& R_enu_ecef, PositionSolution* sol) {
  Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
  for (size_t i = 0; i < pr.size(); ++i) {
    if (!used[i]) continue;
    Eigen::Vector4d g;
    g << -(R_enu_ecef * (pr[i].satellite_ecef - x).normalized()), 1.0;
    N += g * g.transpose();
  }
  Eigen::FullPivLU<Eigen::Matrix4d> lu(N);
  if (lu.rank() < 4) return;
  const Eigen::Matrix4d Q = lu.inverse();
  sol->hdop = std::sqrt(Q(0, 0) + Q(1, 1));
  sol->vdop = std::sqrt(Q(2, 2));
  sol->pdop = std::sqrt(Q(0, 0) + Q(1, 1) + Q(2, 2));
}

}  // namespace

PositionSolution SolvePosition(const std::vector<Pseudorange>& pr,
                               const Eigen::Vector3d& initial_ecef,
                               const Eigen::Matrix3d& R_enu_ecef, const PositionSolverOptions& o) {
  PositionSolution sol;
  sol.used.assign(pr.size(), true);
  sol.num_used = static_cast<int>(pr.size());
  if (sol.num_used < 4) return sol;

  WlsResult r = Wls(pr, sol.used, initial_ecef, o);
  for (int excluded = 0; r.converged && o.raim_threshold > 0 && excluded < o.raim_max_exclusions;
       ++excluded) {
    // Detection needs redundancy: with 4 satellites the residuals are all zero.
    if (sol.num_used < 5) break;
    // Standardised residual: r_i / (sigma_i sqrt(1 - h_ii)), h_ii the weighted leverage.
    int worst = -1, k = 0;
    double worst_z = o.raim_threshold;
    for (size_t i = 0; i < pr.size(); ++i) {
      if (!sol.used[i]) continue;
      const double wi = 1.0 / (pr[i].sigma_m * pr[i].sigma_m);
      const Eigen::Vector4d h = r.H.row(k).transpose();
      const double leverage = wi * h.dot(r.N_inv * h);
      const double z =
          std::abs(r.resid[k]) / (pr[i].sigma_m * std::sqrt(std::max(1e-9, 1.0 - leverage)));
      if (z > worst_z) worst_z = z, worst = static_cast<int>(i);
      ++k;
    }
    if (worst < 0) break;
    sol.used[worst] = false;
    --sol.num_used;
    r = Wls(pr, sol.used, r.x, o);
  }
  sol.converged = r.converged;
  if (!r.converged) return sol;
  sol.position_ecef = r.x;
  sol.clock_bias_m = r.b;
  Dop(pr, sol.used, r.x, R_enu_ecef, &sol);
  return sol;
}

}  // namespace galio
