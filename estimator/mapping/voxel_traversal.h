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
  const Eigen::Vector3d a = from * inv_voxel_size;
  const Eigen::Vector3d b = to * inv_voxel_size;
  const Eigen::Vector3d d = b - a;
  Eigen::Vector3i ijk(static_cast<int>(std::floor(a.x())), static_cast<int>(std::floor(a.y())),
                      static_cast<int>(std::floor(a.z())));
  const Eigen::Vector3i last(static_cast<int>(std::floor(b.x())),
                             static_cast<int>(std::floor(b.y())),
                             static_cast<int>(std::floor(b.z())));
  Eigen::Vector3i step;
  Eigen::Vector3d t_next;   // segment parameter in [0, 1] of the next boundary on each axis
  Eigen::Vector3d t_delta;  // parameter span of one voxel on each axis
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 0) {
      step[i] = 1;
      t_delta[i] = 1.0 / d[i];
      t_next[i] = (ijk[i] + 1 - a[i]) * t_delta[i];
    } else if (d[i] < 0) {
      step[i] = -1;
      t_delta[i] = -1.0 / d[i];
      t_next[i] = (a[i] - ijk[i]) * t_delta[i];
    } else {
      step[i] = 0;
      t_delta[i] = kInf;
      t_next[i] = kInf;
    }
  }
  // The step count is fixed by the end voxels, so rounding in t_next can never run away.
  const int steps =
      std::abs(last.x() - ijk.x()) + std::abs(last.y() - ijk.y()) + std::abs(last.z() - ijk.z());
  visit(static_cast<const Eigen::Vector3i&>(ijk));
  for (int n = 0; n < steps; ++n) {
    int axis = t_next.x() < t_next.y() ? 0 : 1;
    if (t_next.z() < t_next[axis]) axis = 2;
    // Rounding can pick an axis already at its last voxel; the others still have steps left.
    if (ijk[axis] == last[axis]) {
      axis = -1;
      for (int i = 0; i < 3; ++i) {
        if (ijk[i] != last[i] && (axis < 0 || t_next[i] < t_next[axis])) axis = i;
      }
    }
    ijk[axis] += step[axis];
    t_next[axis] += t_delta[axis];
    visit(static_cast<const Eigen::Vector3i&>(ijk));
  }
}

}  // namespace galio
