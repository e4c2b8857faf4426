// The voxels a line segment passes through, in order: the 3D digital differential analyser of
// Amanatides & Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing" (1987). From the voxel
// holding `from`, each step crosses the nearest of the three next voxel boundaries, so every
// voxel the segment touches is visited exactly once at the cost of a few additions.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace galio {

// Calls visit(ijk) for every voxel (edge 1 / inv_voxel_size, voxel ijk spans
// [ijk, ijk + 1) * voxel size) that the segment from -> to passes through, starting with the
// one holding `from` and ending with the one holding `to`. Both ends must be finite.
template <class Visit>
void TraverseVoxels(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double inv_voxel_size,
                    Visit&& visit) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Per axis: current voxel, last voxel, step direction, the segment parameter in [0, 1] of the
  // next boundary and the parameter span of one voxel. Scalars rather than arrays, so the loop
  // runs in registers.
  struct Axis {
    int i, last, step;
    double t_next, t_delta;
  };
  auto setup = [&](double a, double b) {
    Axis x;
    x.i = static_cast<int>(std::floor(a));
    x.last = static_cast<int>(std::floor(b));
    const double d = b - a;
    x.step = d > 0 ? 1 : -1;
    x.t_delta = d != 0 ? std::abs(1.0 / d) : kInf;
    x.t_next = d > 0 ? (x.i + 1 - a) * x.t_delta : (a - x.i) * x.t_delta;
    // An axis at its last voxel never steps again: rounding in t_next cannot overshoot it, and
    // the step count below is exact.
    if (x.i == x.last) x.t_next = kInf;
    return x;
  };
  Axis x = setup(from.x() * inv_voxel_size, to.x() * inv_voxel_size);
  Axis y = setup(from.y() * inv_voxel_size, to.y() * inv_voxel_size);
  Axis z = setup(from.z() * inv_voxel_size, to.z() * inv_voxel_size);
  const int steps = std::abs(x.last - x.i) + std::abs(y.last - y.i) + std::abs(z.last - z.i);
  auto advance = [kInf](Axis* a) {
    a->i += a->step;
    a->t_next = a->i == a->last ? kInf : a->t_next + a->t_delta;
  };
  visit(Eigen::Vector3i(x.i, y.i, z.i));
  for (int n = 0; n < steps; ++n) {
    if (x.t_next <= y.t_next && x.t_next <= z.t_next) {
      advance(&x);
    } else if (y.t_next <= z.t_next) {
      advance(&y);
    } else {
      advance(&z);
    }
    visit(Eigen::Vector3i(x.i, y.i, z.i));
  }
}

}  // namespace galio
