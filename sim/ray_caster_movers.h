// Moving vehicles as the ray caster meets them: each mover's path prepared for pose look-ups
// without trigonometry, its box placed at one instant, and the placements of the distinct
// times of one Cast call kept on the stack. Every LiDAR ray is tested against every mover, so
// the common answer, "this ray passes far from it", must cost a few multiplications.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/scene.h"

namespace galio {

// A mover's box at one instant, as MoverSet::Place fills it (no defaults: the slots of every
// Cast call hold dozens of them and need no initialisation). Its z, the terrain height under
// it, is looked up only when a ray comes within the footprint circle, which few rays ever do.
struct PlacedMover {
  Eigen::Vector3d centre;  // z valid when has_z
  float cos_yaw, sin_yaw;
  Eigen::Vector3f half;     // half extents [m]
  float footprint_radius2;  // squared radius of the circle around the footprint [m^2]
  Material material;
  bool has_z;

  // False when the ray's ground projection stays outside the footprint circle up to tmax: then
  // the ray cannot meet the box, whatever its height. Runs for every ray and mover: inline.
  bool MayHit(const Eigen::Vector3d& origin, const Eigen::Vector3f& direction, float tmax) const {
    // Closest approach of the ground projection to the centre, within [0, tmax].
    const float cx = static_cast<float>(centre.x() - origin.x());
    const float cy = static_cast<float>(centre.y() - origin.y());
    const float dx = direction.x(), dy = direction.y();
    const float a = dx * dx + dy * dy;
    const float along = cx * dx + cy * dy;
    // Most rays pass the circle's centre line at a distance: no division needed to see that.
    const float cross = cx * dy - cy * dx;
    if (cross * cross > footprint_radius2 * a) return false;
    const float t = a > 0.0f ? std::min(std::max(along / a, 0.0f), tmax) : 0.0f;
    const float ex = cx - t * dx, ey = cy - t * dy;
    return ex * ex + ey * ey <= footprint_radius2;
  }
  // Ray against the box for t in (0, tmax): distance and world-frame outward normal. Needs z.
  bool Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3f& direction, float tmax,
                 float* t, Eigen::Vector3f* normal) const;
};

// All movers of a scene. Place() agrees with MoverPoseAt (same arithmetic up to rounding: the
// heading comes as the segment's unit vector instead of cos(atan2(...))).
class MoverSet {
 public:
  MoverSet(const std::vector<MovingVehicle>& movers, const Terrain& terrain);

  int size() const { return static_cast<int>(movers_.size()); }
  double speed_mps(int index) const { return std::abs(movers_[index].speed_mps); }
  // Fills size() placements at time t [s], without z.
  void Place(double t, PlacedMover* placed) const;
  // Sets z: the box stands on the terrain under its centre.
  void SetHeight(int index, PlacedMover* placed) const;

 private:
  struct Segment {
    Eigen::Vector2d a, ab;  // start and extent [m]
    double length;          // [m]
    Eigen::Vector2d unit;   // heading (1, 0) for a zero-length segment, as atan2(0, 0) = 0
  };
  struct Track {
    std::vector<Segment> segments;  // closing segment included for closed paths
    double length = 0;              // [m]
  };
  // Footprint centre and heading at arc length s in [0, length].
  static void Along(const Track& track, double s, Eigen::Vector2d* xy, Eigen::Vector2d* heading);

  Terrain terrain_;
  std::vector<MovingVehicle> movers_;
  std::vector<Track> tracks_;
};

// The movers placed at the distinct times of one call: rays that share a time share the
// placement. Placement is a pure function of time, so when the slots are full they are simply
// reused: the result never depends on the order of the look-ups. Movers that no ray of the call
// can reach are marked once, so that the rays skip them without a look-up.
class MoverSlots {
 public:
  // Every mover may be reached.
  explicit MoverSlots(const MoverSet& set);
  // The call's rays start inside the box [lo, hi], at times in [t_lo, t_hi] [s], and end by
  // tmax [m]: a mover whose footprint, swept by its speed over the time span, lies farther than
  // tmax from the box in the ground plane is out of reach.
  MoverSlots(const MoverSet& set, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double t_lo,
             double t_hi, float tmax);
  MoverSlots(const MoverSlots&) = delete;
  MoverSlots& operator=(const MoverSlots&) = delete;

  int count() const { return count_; }
  bool AnyReachable() const { return reachable_count_ > 0; }
  bool Reachable(int i) const { return reachable_[i] != 0; }
  // count() placements at time t; valid until the next call. nullptr when there are no movers.
  PlacedMover* At(double t) {
    // Batches of rays tend to cycle through their times: the last slot and the one after it
    // are tried first.
    if (last_ >= 0) {
      if (slot_times_[last_] == t) return placed_ + last_ * count_;
      const int after = last_ + 1;
      if (after < used_ && slot_times_[after] == t) {
        last_ = after;
        return placed_ + after * count_;
      }
    }
    return Find(t);
  }
  // Makes placement i of the block returned by At() ready for Intersect.
  void NeedHeight(PlacedMover* block, int i) const {
    if (!block[i].has_z) set_.SetHeight(i, &block[i]);
  }

 private:
  static constexpr int kInline = 64;  // placements and flags held on the stack

  PlacedMover* Find(double t);  // searches the slots, or places the movers into one

  const MoverSet& set_;
  const int count_;
  int slots_;  // distinct times held at once
  int used_ = 0;
  int last_ = -1;  // slot of the previous look-up
  int next_ = 0;   // slot to overwrite when full
  int reachable_count_;
  PlacedMover inline_[kInline];
  double times_[kInline];
  unsigned char reachable_inline_[kInline];
  // Only for scenes with more than kInline movers.
  std::vector<PlacedMover> heap_;
  std::vector<double> heap_times_;
  std::vector<unsigned char> heap_reachable_;
  PlacedMover* placed_;
  double* slot_times_;
  unsigned char* reachable_;
};

}  // namespace galio
