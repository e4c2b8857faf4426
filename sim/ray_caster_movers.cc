#include "sim/ray_caster_movers.h"

#include <algorithm>
#include <cmath>

#include "sim/ray_shapes.h"

namespace galio {

// The footprint circle is widened by this much [m] so that float rounding can never reject a
// ray that grazes a corner of the box (the corners lie on the exact circle).
constexpr float kFootprintSlack = 0.01f;

bool PlacedMover::Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3f& direction,
                            float tmax, float* t, Eigen::Vector3f* normal) const {
  // Into the mover's frame: x along its heading.
  const Eigen::Vector3f p = (origin - centre).cast<float>();
  const Eigen::Vector3f o(cos_yaw * p.x() + sin_yaw * p.y(), -sin_yaw * p.x() + cos_yaw * p.y(),
                          p.z());
  const Eigen::Vector3f d(cos_yaw * direction.x() + sin_yaw * direction.y(),
                          -sin_yaw * direction.x() + cos_yaw * direction.y(), direction.z());
  Eigen::Vector3f n;
  if (!RayBoxLocal(o, d, half, 0.0f, tmax, t, &n)) return false;
  *normal =
      Eigen::Vector3f(cos_yaw * n.x() - sin_yaw * n.y(), sin_yaw * n.x() + cos_yaw * n.y(), n.z());
  return true;
}

MoverSet::MoverSet(const std::vector<MovingVehicle>& movers, const Terrain& terrain)
    : terrain_(terrain), movers_(movers) {
  for (const MovingVehicle& m : movers_) {
    Track track;
    const size_t n = m.path.size();
    const size_t segments = n < 2 ? 0 : (m.closed ? n : n - 1);
    for (size_t i = 0; i < segments; ++i) {
      Segment seg;
      seg.a = m.path[i];
      seg.ab = m.path[(i + 1) % n] - seg.a;
      seg.length = seg.ab.norm();
      seg.unit = seg.length > 0 ? Eigen::Vector2d(seg.ab / seg.length) : Eigen::Vector2d(1, 0);
      track.length += seg.length;
      track.segments.push_back(seg);
    }
    tracks_.push_back(std::move(track));
  }
}

void MoverSet::Along(const Track& track, double s, Eigen::Vector2d* xy, Eigen::Vector2d* heading) {
  const size_t segments = track.segments.size();
  for (size_t i = 0; i < segments; ++i) {
    const Segment& seg = track.segments[i];
    if (s <= seg.length || i + 1 == segments) {
      const double f = seg.length > 0 ? std::min(1.0, std::max(0.0, s / seg.length)) : 0.0;
      *xy = seg.a + f * seg.ab;
      *heading = seg.unit;
      return;
    }
    s -= seg.length;
  }
}

void MoverSet::Place(double t, PlacedMover* placed) const {
  for (size_t i = 0; i < movers_.size(); ++i) {
    const MovingVehicle& m = movers_[i];
    const Track& track = tracks_[i];
    Eigen::Vector2d xy(0, 0), heading(1, 0);
    if (track.segments.empty() || !(track.length > 0)) {
      // Fewer than two points, or all in one place: the mover stands still.
      if (!m.path.empty()) xy = m.path[0];
    } else {
      const double length = track.length;
      const double s = m.start_offset_m + m.speed_mps * t;
      if (m.closed) {
        double phase = std::fmod(s, length);
        if (phase < 0) phase += length;
        Along(track, phase, &xy, &heading);
      } else {
        // Back and forth: a period of 2 * length, reversed heading on the way back.
        double phase = std::fmod(s, 2.0 * length);
        if (phase < 0) phase += 2.0 * length;
        if (phase <= length) {
          Along(track, phase, &xy, &heading);
        } else {
          Along(track, 2.0 * length - phase, &xy, &heading);
          heading = -heading;
        }
      }
    }
    PlacedMover& p = placed[i];
    p.centre = Eigen::Vector3d(xy.x(), xy.y(), 0.0);
    p.cos_yaw = static_cast<float>(heading.x());
    p.sin_yaw = static_cast<float>(heading.y());
    p.half = (0.5 * m.size).cast<float>();
    const float r = std::hypot(p.half.x(), p.half.y()) + kFootprintSlack;
    p.footprint_radius2 = r * r;
    p.material = m.material;
    p.has_z = false;
  }
}

void MoverSet::SetHeight(int index, PlacedMover* placed) const {
  const MovingVehicle& m = movers_[index];
  placed->centre.z() = terrain_.Height(placed->centre.x(), placed->centre.y()) + 0.5 * m.size.z();
  placed->has_z = true;
}

MoverSlots::MoverSlots(const MoverSet& set) : set_(set), count_(set.size()) {
  if (count_ == 0) {
    slots_ = 0;
    placed_ = nullptr;
    slot_times_ = nullptr;
    reachable_ = nullptr;
  } else if (count_ <= kInline) {
    slots_ = kInline / count_;
    placed_ = inline_;
    slot_times_ = times_;
    reachable_ = reachable_inline_;
  } else {
    slots_ = 4;
    heap_.resize(static_cast<size_t>(slots_) * count_);
    heap_times_.resize(slots_);
    heap_reachable_.resize(count_);
    placed_ = heap_.data();
    slot_times_ = heap_times_.data();
    reachable_ = heap_reachable_.data();
  }
  for (int i = 0; i < count_; ++i) reachable_[i] = 1;
  reachable_count_ = count_;
}

MoverSlots::MoverSlots(const MoverSet& set, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                       double t_lo, double t_hi, float tmax)
    : MoverSlots(set) {
  if (count_ == 0) return;
  const PlacedMover* placed = At(t_lo);
  reachable_count_ = 0;
  for (int i = 0; i < count_; ++i) {
    const Eigen::Vector2d c = placed[i].centre.head<2>();
    const double dx = std::max({lo.x() - c.x(), 0.0, c.x() - hi.x()});
    const double dy = std::max({lo.y() - c.y(), 0.0, c.y() - hi.y()});
    const double reach = tmax + std::sqrt(static_cast<double>(placed[i].footprint_radius2)) +
                         set_.speed_mps(i) * (t_hi - t_lo);
    reachable_[i] = dx * dx + dy * dy <= reach * reach;
    reachable_count_ += reachable_[i];
  }
}

PlacedMover* MoverSlots::Find(double t) {
  const int count = count_;
  if (count == 0) return nullptr;
  for (int i = 0; i < used_; ++i) {
    if (slot_times_[i] == t) {
      last_ = i;
      return placed_ + i * count;
    }
  }
  int slot;
  if (used_ < slots_) {
    slot = used_++;
  } else {
    slot = next_;
    next_ = (next_ + 1) % slots_;
  }
  slot_times_[slot] = t;
  set_.Place(t, placed_ + slot * count);
  last_ = slot;
  return placed_ + slot * count;
}

}  // namespace galio
