// Teach and repeat for a drive in a saved map (`galio drive --map`): the route, given relative
// to where the car started, is laid onto the path the map's sessions drove (their keyframes),
// which the car has with the map, and the car steers on its offset from that taught path.
//
// Found in the map, the car knows its start in the map's frame, and the route relative to that
// start; but the map's heading at the start is off by the map's local shape error (0.15 deg on
// the harbor's single-session map), and over 600 m of route that lever put the route 1.85 m
// from where the mapping car drove. So:
//   1. Fit: the taught path's points (the keyframes that saw more than the ground: on an open
//      quay the mapping car's pose was its odometry, not the map's), taken into the route frame
//      through the start found in the map, are matched to the route's nearest points (within
//      gate_m), and one 2D rigid motion (x, y, yaw; Kabsch) is solved for, repeatedly.
//      Accepted when at least min_share of those points match with an RMS under max_rms_m (a
//      map of this route) and min_gain_m below the start's own; otherwise the start found in
//      the map stays the route frame.
//   2. Repeat: a pose is moved by the offset, at the taught point nearest it, from the taught
//      path to the route, averaged over smooth_radius_m: the car is on the route when it is
//      where the mapping car was, whatever the map's shape error; the mapping car's own wander
//      about the route (up to 0.08 m) is averaged out, not repeated. Keyframes the fit did not
//      use take the offset of the last one it did (the car crossing a blind stretch carries
//      the offset it entered with).
// Plain geometry; no truth enters: the route is what the car is given, the keyframes are the
// map's.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace galio {

struct TaughtRouteConfig {
  double gate_m = 3.0;     // a taught point farther than this from the route is unmatched [m]
  double max_rms_m = 0.5;  // a fit is accepted under this RMS of the matched points [m]
  double min_share = 0.5;  // and with at least this share of the fixed points matched [-]
  // and when it lowers the RMS from the start found in the map by at least this: a map whose
  // heading is right already is left as found (the mapping car's own corner cutting would
  // turn the fit by hundredths of a degree, and the repeat would copy it) [m].
  double min_gain_m = 0.05;
  int iterations = 20;    // of the fit [-]
  double reach_m = 10.0;  // a pose farther than this from the taught path is not moved [m]
  // The offsets are averaged over the taught points within this radius: the map's shape error
  // changes over tens of metres, the mapping car's own wander about the route over a few (it
  // is not to be repeated) [m].
  double smooth_radius_m = 15.0;
  // A keyframe with fewer edge, surface and pole points than this saw only the ground [-].
  int min_structure_points = 30;
};

class TaughtRoute {
 public:
  // route_xy: the route as the car is given it, in the route frame, densely sampled (1 m);
  // taught_xy: the map's keyframe positions, in the map frame, in the order they were driven;
  // fixed: whether each keyframe saw enough besides the ground to fix its position across
  // the route (empty: all did). Throws std::invalid_argument when the sizes differ.
  TaughtRoute(std::vector<Eigen::Vector2d> route_xy, std::vector<Eigen::Vector2d> taught_xy,
              std::vector<bool> fixed = {}, const TaughtRouteConfig& config = {});

  // The route frame in the map, refined from T_map_route (the start found in the map) by the
  // fit; nullopt when the taught path is not of this route. Also readies Repeat().
  std::optional<Eigen::Isometry3d> Fit(const Eigen::Isometry3d& T_map_route);
  bool fitted() const { return !offsets_.empty(); }
  double rms_m() const { return rms_m_; }
  double rms_found_m() const { return rms_found_m_; }  // of the start found in the map [m]

  // A pose in the route frame, moved by the taught path's offset from the route nearest it
  // (unchanged before a fit, or beyond reach_m of the taught path).
  Eigen::Isometry3d Repeat(const Eigen::Isometry3d& T_route_imu) const;

 private:
  // The route's point nearest p, and its distance.
  std::pair<Eigen::Vector2d, double> NearestOnRoute(const Eigen::Vector2d& p) const;
  // Each matched point's offset averaged over the matched points within smooth_radius_m.
  void SmoothOffsets(const std::vector<bool>& matched);

  TaughtRouteConfig config_;
  std::vector<Eigen::Vector2d> route_, taught_map_;
  std::vector<bool> fixed_;
  std::vector<Eigen::Vector2d> taught_route_;  // taught points in the fitted route frame
  std::vector<Eigen::Vector2d> offsets_;       // from each taught point to the route, smoothed
  double rms_m_ = 0, rms_found_m_ = 0;
};

}  // namespace galio
