// Single-epoch GNSS position: iterative weighted least squares for ECEF position and receiver
// clock bias from pseudoranges, dilution of precision from the geometry, and a residual test
// (RAIM-like fault exclusion) that drops grossly inconsistent satellites one at a time.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace galio {

struct Pseudorange {
  Eigen::Vector3d satellite_ecef = Eigen::Vector3d::Zero();  // [m]
  double range_m = 0;                                        // measured pseudorange [m]
  double sigma_m = 1;  // the receiver's a-priori standard deviation, sets the weight [m]
};

struct PositionSolverOptions {
  int max_iterations = 10;
  double convergence_m = 1e-4;  // stop when the position update is smaller [m]
  double raim_threshold = 5.0;  // exclude when a standardised residual exceeds this; 0: off
  int raim_max_exclusions = 3;  // at most this many satellites dropped per epoch
};

struct PositionSolution {
  bool converged = false;
  Eigen::Vector3d position_ecef = Eigen::Vector3d::Zero();  // [m]
  double clock_bias_m = 0;                                  // c * receiver clock offset [m]
  std::vector<bool> used;  // per input pseudorange: in the final solution (not excluded)
  int num_used = 0;
  double hdop = 99.99, vdop = 99.99, pdop = 99.99;  // unweighted, from the used satellites
};

// Solves from `initial_ecef` (any point within a few hundred km will do; the clock starts at 0).
// DOPs are expressed in the ENU frame given by R_enu_ecef. Needs at least 4 pseudoranges;
// fewer, or a singular geometry, returns converged == false.
PositionSolution SolvePosition(const std::vector<Pseudorange>& pseudoranges,
                               const Eigen::Vector3d& initial_ecef,
                               const Eigen::Matrix3d& R_enu_ecef,
                               const PositionSolverOptions& options);

}  // namespace galio
