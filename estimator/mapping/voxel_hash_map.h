// A flat hash map from integer voxel coordinates to a small value: open addressing, linear
// probing, a power-of-two table at most half full, each slot holding its key and value, so a
// lookup costs one cache miss and no pointer chase. The map builder keeps millions of voxels in
// these (per-scan downsampling, free-space carving, the output voxel filter), where
// std::unordered_map's node per entry would cost three times the memory and several misses.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace galio {

// Coordinates are packed into 21 bits each: |i|, |j|, |k| <= kVoxelCoordinateLimit.
constexpr int kVoxelCoordinateLimit = (1 << 20) - 1;

[[noreturn]] __attribute__((noinline, cold)) inline void ThrowVoxelOutOfRange(
    const Eigen::Vector3d& p) {
  throw std::runtime_error("voxel grid: point (" + std::to_string(p.x()) + ", " +
                           std::to_string(p.y()) + ", " + std::to_string(p.z()) +
                           ") is not finite or beyond the voxel key range");
}

// Integer coordinates of the voxel (edge 1 / inv_voxel_size) holding p. Throws
// std::runtime_error naming the point when it is not finite or beyond the key range.
inline Eigen::Vector3i VoxelCoordinates(const Eigen::Vector3d& p, double inv_voxel_size) {
  const Eigen::Vector3d s = p * inv_voxel_size;
  // Written so that NaN fails the test too.
  if (!(s.cwiseAbs().maxCoeff() < kVoxelCoordinateLimit)) ThrowVoxelOutOfRange(p);
  return Eigen::Vector3i(static_cast<int>(std::floor(s.x())), static_cast<int>(std::floor(s.y())),
                         static_cast<int>(std::floor(s.z())));
}

// Value: small and copyable; a new entry starts as Value{}.
template <class Value>
class VoxelHashMap {
 public:
  VoxelHashMap() { Allocate(kInitialSlotBits); }

  // The value of voxel ijk (within the key range, as VoxelCoordinates returns it), inserted
  // as Value{} when new. The reference is valid until the next insertion.
  Value& FindOrInsert(const Eigen::Vector3i& ijk, bool* inserted = nullptr) {
    const uint64_t key = Pack(ijk);
    size_t i = Probe(key);
    const bool is_new = slots_[i].key != key;
    if (is_new) {
      if (2 * (size_ + 1) > slots_.size()) {
        Grow();
        i = Probe(key);
      }
      slots_[i] = Slot{key, Value{}};
      ++size_;
    }
    if (inserted) *inserted = is_new;
    return slots_[i].value;
  }
  // The value of voxel ijk, or nullptr. Any ijk may be asked.
  const Value* Find(const Eigen::Vector3i& ijk) const {
    if (!InRange(ijk)) return nullptr;
    const Slot& s = slots_[Probe(Pack(ijk))];
    return s.key == kEmpty ? nullptr : &s.value;
  }
  Value* Find(const Eigen::Vector3i& ijk) {
    return const_cast<Value*>(static_cast<const VoxelHashMap&>(*this).Find(ijk));
  }
  // Asks the memory system for ijk's slot ahead of a lookup: a loop over many points that
  // prefetches a few ahead waits for one miss at a time instead of each in turn.
  void Prefetch(const Eigen::Vector3i& ijk) const {
    if (InRange(ijk)) __builtin_prefetch(&slots_[Home(Pack(ijk))]);
  }

  // f(ijk, value) for every voxel, in no particular order.
  template <class F>
  void ForEach(F&& f) const {
    for (const Slot& s : slots_) {
      if (s.key != kEmpty) f(Unpack(s.key), s.value);
    }
  }

  size_t size() const { return size_; }
  // Forgets every voxel but keeps the table's memory (per-scan reuse).
  void Clear() {
    for (Slot& s : slots_) s.key = kEmpty;
    size_ = 0;
  }
  size_t MemoryBytes() const { return slots_.capacity() * sizeof(Slot); }

 private:
  static constexpr int kInitialSlotBits = 10;
  static constexpr int kKeyBits = 21;
  static constexpr int64_t kKeyOffset = int64_t{1} << (kKeyBits - 1);
  static constexpr uint64_t kKeyMask = (uint64_t{1} << kKeyBits) - 1;
  static constexpr uint64_t kEmpty = ~uint64_t{0};  // never a packed key (bit 63 is unused)
  struct Slot {
    uint64_t key = kEmpty;
    Value value{};
  };

  static bool InRange(const Eigen::Vector3i& ijk) {
    return ijk.cwiseAbs().maxCoeff() <= kVoxelCoordinateLimit;
  }
  static uint64_t Pack(const Eigen::Vector3i& ijk) {
    return (static_cast<uint64_t>(ijk.x() + kKeyOffset) & kKeyMask) |
           ((static_cast<uint64_t>(ijk.y() + kKeyOffset) & kKeyMask) << kKeyBits) |
           ((static_cast<uint64_t>(ijk.z() + kKeyOffset) & kKeyMask) << (2 * kKeyBits));
  }
  static Eigen::Vector3i Unpack(uint64_t key) {
    auto field = [key](int i) {
      return static_cast<int>(static_cast<int64_t>((key >> (i * kKeyBits)) & kKeyMask) -
                              kKeyOffset);
    };
    return Eigen::Vector3i(field(0), field(1), field(2));
  }
  // Fibonacci hashing: the top bits of key * 2^64 / phi index the table.
  size_t Home(uint64_t key) const {
    return static_cast<size_t>((key * 0x9e3779b97f4a7c15ULL) >> shift_);
  }
  // Slot holding key, or the empty slot where it would go.
  size_t Probe(uint64_t key) const {
    size_t i = Home(key);
    while (slots_[i].key != key && slots_[i].key != kEmpty) i = (i + 1) & mask_;
    return i;
  }
  void Allocate(int bits) {
    slots_ = std::vector<Slot>();
    slots_.reserve(size_t{1} << bits);
    AdviseHugePages(slots_.data(), sizeof(Slot) << bits);
    slots_.assign(size_t{1} << bits, Slot{});
    mask_ = slots_.size() - 1;
    shift_ = 64 - bits;
  }
  // A table of hundreds of megabytes probed at random spends much of its time on TLB misses;
  // transparent huge pages (2 MB) cut them (the output map builds about 40 % faster). Only a
  // hint: the kernel may ignore it.
  static void AdviseHugePages(const void* data, size_t bytes) {
#ifdef __linux__
    constexpr uintptr_t kHuge = uintptr_t{2} << 20;
    const uintptr_t begin = reinterpret_cast<uintptr_t>(data);
    const uintptr_t lo = (begin + kHuge - 1) & ~(kHuge - 1), hi = (begin + bytes) & ~(kHuge - 1);
    if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#endif
  }
  void Grow() {
    std::vector<Slot> old;
    old.swap(slots_);
    Allocate(64 - shift_ + 1);
    for (const Slot& s : old) {
      if (s.key != kEmpty) slots_[Probe(s.key)] = s;
    }
  }

  std::vector<Slot> slots_;  // size a power of two
  size_t mask_ = 0;
  int shift_ = 64;  // 64 - log2(slots_.size())
  size_t size_ = 0;
};

}  // namespace galio
