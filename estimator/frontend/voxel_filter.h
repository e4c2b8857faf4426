// Voxel-grid downsampling that keeps measured points: for each occupied voxel it selects the
// input point nearest the voxel's centroid, not the centroid itself, so every output point
// keeps a real firing time and ring (an average of points fired a whole revolution apart, as
// at the scan seam, would have a time that belongs to none of them).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace galio {

class VoxelDownsampler {
 public:
  // leaf_m: voxel edge [m], > 0; throws ConfigError otherwise.
  explicit VoxelDownsampler(double leaf_m);

  // Replaces *chosen by the indices into `points` of one point per occupied voxel, in the
  // order the voxels are first met. Reuses its buffers: after the largest input has been seen
  // it does not allocate.
  void Downsample(const std::vector<Eigen::Vector3f>& points, std::vector<int32_t>* chosen);

 private:
  struct Slot {
    int64_t key;
    int32_t voxel;  // -1: empty
  };
  struct Voxel {
    Eigen::Vector3f sum;  // then the centroid
    int count;
    int best;         // index of the point nearest the centroid so far
    float best_dist;  // its squared distance [m^2]
  };

  int64_t Key(const Eigen::Vector3f& p) const;
  // The voxel of `key`, created if new.
  int Find(int64_t key);

  double inv_leaf_;
  std::vector<Slot> slots_;  // open addressing, power-of-two size, more slots than points
  std::vector<Voxel> voxels_;
  std::vector<int32_t> voxel_of_point_;
  uint64_t mask_ = 0;
};

}  // namespace galio
