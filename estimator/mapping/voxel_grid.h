// One class of map points in a flat voxel hash: the storage under VoxelMap.
//
// Layout, chosen so a neighbour query touches few cache lines per voxel and follows no
// pointers: an open-addressing table (linear probing, power-of-two size, at most half full) maps
// a packed voxel key to a voxel index; voxel i owns slots [i * capacity, (i + 1) * capacity) of
// one float array of point offsets from the voxel's corner. Offsets in [0, voxel size) keep
// float precision (1e-7 m) wherever the map lies, at half the memory of doubles.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace galio {

class VoxelGrid {
 public:
  // A voxel's points: corner + offsets[i] for i < count.
  struct View {
    Eigen::Vector3d corner;
    const Eigen::Vector3f* offsets = nullptr;
    int count = 0;
  };

  // capacity: points per voxel; spacing_m: a point closer than this to one already in its
  // voxel is merged into the nearest such, which becomes the mean of up to max_merge samples
  // (1: the first one stays).
  VoxelGrid(double voxel_size_m, int capacity, double spacing_m, int max_merge);

  // Integer voxel coordinates of a point; throws std::runtime_error when not finite or beyond
  // the key range (2^20 voxels from the origin).
  Eigen::Vector3i Coordinates(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d s = p * inv_voxel_size_;
    // Written so that NaN fails the test too.
    if (!(s.cwiseAbs().maxCoeff() < kCoordinateLimit)) ThrowOutOfRange(p);
    return s.array().floor().cast<int>().matrix();
  }

  // Adds p as a new point unless its voxel holds one within the spacing (then p is merged into
  // it) or is full. Returns whether p became a new point.
  bool Insert(const Eigen::Vector3d& p);
  // The voxel at ijk; false when empty.
  bool Find(const Eigen::Vector3i& ijk, View* view) const {
    const Slot& s = slots_[Probe(Pack(ijk))];
    if (s.key == kEmpty) return false;
    view->corner = ijk.cast<double>() * voxel_size_;
    view->offsets = offsets_.data() + static_cast<size_t>(s.voxel) * capacity_;
    view->count = s.count;
    return true;
  }
  // Moves every point by T (the world frame turned), keeping each point and its weight of
  // merged sightings; only a voxel the turn crowds past its capacity loses points.
  void Transform(const Eigen::Isometry3d& T);
  // Drops voxels whose centre is farther than radius_m from centre; returns points removed.
  size_t RemoveFarFrom(const Eigen::Vector3d& centre, double radius_m);
  void Clear();

  size_t num_points() const { return num_points_; }
  size_t num_voxels() const { return keys_.size(); }
  size_t MemoryBytes() const;
  void AppendPoints(std::vector<Eigen::Vector3d>* out) const;

 private:
  // Integer voxel coordinates are packed into 21 bits each.
  static constexpr int kKeyBits = 21;
  static constexpr int64_t kKeyLimit = int64_t{1} << (kKeyBits - 1);
  static constexpr uint64_t kKeyMask = (uint64_t{1} << kKeyBits) - 1;
  static constexpr double kCoordinateLimit = static_cast<double>(kKeyLimit - 1);
  static constexpr uint64_t kEmpty = ~uint64_t{0};  // never a packed key (bit 63 is unused)
  struct Slot {
    uint64_t key = kEmpty;
    uint32_t voxel = 0;
    uint16_t count = 0;  // points in the voxel, here to save Find() a cache miss
  };

  static uint64_t Pack(const Eigen::Vector3i& ijk) {
    return (static_cast<uint64_t>(ijk.x() + kKeyLimit) & kKeyMask) |
           ((static_cast<uint64_t>(ijk.y() + kKeyLimit) & kKeyMask) << kKeyBits) |
           ((static_cast<uint64_t>(ijk.z() + kKeyLimit) & kKeyMask) << (2 * kKeyBits));
  }
  static Eigen::Vector3i Unpack(uint64_t key);
  // Fibonacci hashing: the top bits of key * 2^64 / phi index the table.
  size_t Home(uint64_t key) const {
    return static_cast<size_t>((key * 0x9e3779b97f4a7c15ULL) >> shift_);
  }
  Eigen::Vector3d Corner(uint64_t key) const;
  // Slot holding key, or the empty slot where it would go.
  size_t Probe(uint64_t key) const {
    size_t i = Home(key);
    while (slots_[i].key != key && slots_[i].key != kEmpty) i = (i + 1) & mask_;
    return i;
  }
  // The slot of voxel ijk, created empty if it does not exist.
  size_t SlotFor(const Eigen::Vector3i& ijk);
  [[noreturn]] static void ThrowOutOfRange(const Eigen::Vector3d& p);
  void Grow();
  void EraseSlot(size_t slot);
  void RemoveVoxel(uint32_t voxel);

  double voxel_size_;
  double inv_voxel_size_;
  int capacity_;
  float spacing_sq_;
  uint8_t max_merge_;
  std::vector<Slot> slots_;  // size a power of two
  size_t mask_ = 0;
  int shift_ = 64;                        // 64 - log2(slots_.size())
  std::vector<uint64_t> keys_;            // per voxel
  std::vector<Eigen::Vector3f> offsets_;  // capacity_ per voxel
  std::vector<uint8_t> merged_;           // samples averaged into each point, capacity_ per voxel
  size_t num_points_ = 0;
};

}  // namespace galio
