#include "estimator/mapping/voxel_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace galio {
namespace {

constexpr int kInitialSlotBits = 10;
constexpr size_t kInitialSlots = size_t{1} << kInitialSlotBits;

}  // namespace

VoxelGrid::VoxelGrid(double voxel_size_m, int capacity, double spacing_m, int max_merge)
    : voxel_size_(voxel_size_m),
      inv_voxel_size_(1.0 / voxel_size_m),
      capacity_(capacity),
      spacing_sq_(static_cast<float>(spacing_m * spacing_m)),
      max_merge_(static_cast<uint8_t>(std::clamp(max_merge, 1, 255))),
      slots_(kInitialSlots),
      mask_(kInitialSlots - 1),
      shift_(64 - kInitialSlotBits) {
  if (!(voxel_size_m > 0) || capacity < 1 || capacity > 65535) {
    throw std::runtime_error("VoxelGrid: voxel size must be > 0 and capacity in [1, 65535]");
  }
}

void VoxelGrid::ThrowOutOfRange(const Eigen::Vector3d& p) {
  throw std::runtime_error("VoxelGrid: point (" + std::to_string(p.x()) + ", " +
                           std::to_string(p.y()) + ", " + std::to_string(p.z()) +
                           ") is not finite or beyond the voxel key range");
}

Eigen::Vector3i VoxelGrid::Unpack(uint64_t key) {
  auto field = [key](int i) {
    return static_cast<int>(static_cast<int64_t>((key >> (i * kKeyBits)) & kKeyMask) - kKeyLimit);
  };
  return Eigen::Vector3i(field(0), field(1), field(2));
}

Eigen::Vector3d VoxelGrid::Corner(uint64_t key) const {
  return Unpack(key).cast<double>() * voxel_size_;
}

void VoxelGrid::Grow() {
  std::vector<Slot> old;
  old.swap(slots_);
  slots_.assign(old.size() * 2, Slot{});
  mask_ = slots_.size() - 1;
  --shift_;
  for (const Slot& s : old) {
    if (s.key != kEmpty) slots_[Probe(s.key)] = s;
  }
}

size_t VoxelGrid::SlotFor(const Eigen::Vector3i& ijk) {
  const uint64_t key = Pack(ijk);
  size_t slot = Probe(key);
  if (slots_[slot].key == kEmpty) {
    if (2 * (keys_.size() + 1) > slots_.size()) {
      Grow();
      slot = Probe(key);
    }
    slots_[slot] = Slot{key, static_cast<uint32_t>(keys_.size()), 0};
    keys_.push_back(key);
    offsets_.resize(offsets_.size() + capacity_);
    merged_.resize(merged_.size() + capacity_);
  }
  return slot;
}

void VoxelGrid::Transform(const Eigen::Isometry3d& T) {
  struct Moved {
    Eigen::Vector3d p;
    uint8_t merged;
  };
  std::vector<Moved> moved;
  moved.reserve(num_points_);
  for (size_t v = 0; v < keys_.size(); ++v) {
    const Eigen::Vector3d corner = Corner(keys_[v]);
    const size_t base = v * capacity_;
    const int count = slots_[Probe(keys_[v])].count;
    for (int i = 0; i < count; ++i) {
      moved.push_back({T * (corner + offsets_[base + i].cast<double>()), merged_[base + i]});
    }
  }
  Clear();
  // Placed as they are, not inserted: neighbours the new voxel boundaries bring within the
  // spacing stay two points, and each keeps the weight of its sightings.
  for (const Moved& m : moved) {
    const Eigen::Vector3i ijk = Coordinates(m.p);
    const size_t slot = SlotFor(ijk);
    const int count = slots_[slot].count;
    if (count >= capacity_) continue;  // a voxel the turn crowded past its capacity
    const size_t base = static_cast<size_t>(slots_[slot].voxel) * capacity_;
    offsets_[base + count] = (m.p - ijk.cast<double>() * voxel_size_).cast<float>();
    merged_[base + count] = m.merged;
    ++slots_[slot].count;
    ++num_points_;
  }
}

bool VoxelGrid::Insert(const Eigen::Vector3d& p) {
  const Eigen::Vector3i ijk = Coordinates(p);
  const size_t slot = SlotFor(ijk);
  const size_t base = static_cast<size_t>(slots_[slot].voxel) * capacity_;
  const int count = slots_[slot].count;
  const Eigen::Vector3f offset = (p - ijk.cast<double>() * voxel_size_).cast<float>();
  Eigen::Vector3f* points = offsets_.data() + base;
  int nearest = -1;
  float nearest_sq = spacing_sq_;
  for (int i = 0; i < count; ++i) {
    const float d_sq = (points[i] - offset).squaredNorm();
    if (d_sq < nearest_sq) nearest = i, nearest_sq = d_sq;
  }
  if (nearest >= 0) {
    // A running mean over the first max_merge samples: repeated sightings average the
    // range noise out of the map instead of keeping the first one's.
    uint8_t& n = merged_[base + nearest];
    if (n < max_merge_) {
      ++n;
      points[nearest] += (offset - points[nearest]) / static_cast<float>(n);
    }
    return false;
  }
  if (count >= capacity_) return false;
  points[count] = offset;
  merged_[base + count] = 1;
  ++slots_[slot].count;
  ++num_points_;
  return true;
}

void VoxelGrid::EraseSlot(size_t i) {
  // Backward-shift deletion: move later entries of the probe run into the hole unless that
  // would put them before their home slot, so lookups never need tombstones.
  size_t j = i;
  while (true) {
    j = (j + 1) & mask_;
    if (slots_[j].key == kEmpty) break;
    const size_t home = Home(slots_[j].key);
    const bool home_in_gap = i <= j ? (home > i && home <= j) : (home > i || home <= j);
    if (home_in_gap) continue;
    slots_[i] = slots_[j];
    i = j;
  }
  slots_[i] = Slot{};
}

void VoxelGrid::RemoveVoxel(uint32_t v) {
  const size_t slot = Probe(keys_[v]);
  num_points_ -= slots_[slot].count;
  EraseSlot(slot);
  // Move the last voxel into the gap so the arrays stay dense.
  const uint32_t last = static_cast<uint32_t>(keys_.size() - 1);
  if (v != last) {
    keys_[v] = keys_[last];
    std::copy_n(offsets_.begin() + static_cast<size_t>(last) * capacity_, capacity_,
                offsets_.begin() + static_cast<size_t>(v) * capacity_);
    std::copy_n(merged_.begin() + static_cast<size_t>(last) * capacity_, capacity_,
                merged_.begin() + static_cast<size_t>(v) * capacity_);
    slots_[Probe(keys_[v])].voxel = v;
  }
  keys_.pop_back();
  offsets_.resize(offsets_.size() - capacity_);
  merged_.resize(merged_.size() - capacity_);
}

size_t VoxelGrid::RemoveFarFrom(const Eigen::Vector3d& centre, double radius_m) {
  const size_t before = num_points_;
  const double r_sq = radius_m * radius_m;
  const Eigen::Vector3d half(0.5 * voxel_size_, 0.5 * voxel_size_, 0.5 * voxel_size_);
  for (size_t v = keys_.size(); v-- > 0;) {
    // Walking backwards, the voxel moved into a gap has already been visited.
    if ((Corner(keys_[v]) + half - centre).squaredNorm() > r_sq) {
      RemoveVoxel(static_cast<uint32_t>(v));
    }
  }
  return before - num_points_;
}

void VoxelGrid::Clear() {
  slots_.assign(kInitialSlots, Slot{});
  mask_ = kInitialSlots - 1;
  shift_ = 64 - kInitialSlotBits;
  keys_.clear();
  offsets_.clear();
  merged_.clear();
  num_points_ = 0;
}

size_t VoxelGrid::MemoryBytes() const {
  return slots_.capacity() * sizeof(Slot) + keys_.capacity() * sizeof(uint64_t) +
         offsets_.capacity() * sizeof(Eigen::Vector3f) + merged_.capacity();
}

void VoxelGrid::AppendPoints(std::vector<Eigen::Vector3d>* out) const {
  for (size_t v = 0; v < keys_.size(); ++v) {
    const Eigen::Vector3d corner = Corner(keys_[v]);
    const Eigen::Vector3f* points = offsets_.data() + v * capacity_;
    const int count = slots_[Probe(keys_[v])].count;
    for (int i = 0; i < count; ++i) out->push_back(corner + points[i].cast<double>());
  }
}

}  // namespace galio
