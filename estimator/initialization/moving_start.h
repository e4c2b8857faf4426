// A moving start: without a static IMU window at the first revolution, gravity's direction is
// not known yet, so the first revolutions are LiDAR-only odometry. Over them, the change of
// the LiDAR's velocity (central differences of its positions) minus the IMU's preintegrated
// specific force is gravity,
//   v_j - v_i = g (t_j - t_i) + R_i dv_ij,
// and the frame is turned about its origin (no change of yaw) so that g points down -z. Then
// the IMU takes over (Estimator::FinishBootstrap re-seeds map and window in the new frame).
//
// An IMU gap inside the gravity window longer than a short hiccup (the estimator decides:
// gaps.bootstrap_bridge_max_s) restarts the window after the gap rather than bridging it:
// after initialisation a bridged gap only weakens one preintegration factor (its
// covariance grows with the gap, so the LiDAR outweighs it), but here dv_ij enters one
// unweighted equation and the interpolated readings' error goes straight into g, so into the
// tilt of the whole frame (0.15 m/s of unseen velocity change over the 0.8 s window is a
// degree). The revolutions before the gap stay in the map: the LiDAR saw them.
//
// Where the LiDAR cannot see the motion along some direction (a quay, a tunnel: the
// registration's degenerate directions), the LiDAR's velocity along it says nothing: a car
// pulling away there looks to the LiDAR as if it stood still, and the IMU's forward specific
// force would go into g as a tilt (9 degrees at 1.5 m/s^2). For a road vehicle such a
// direction runs along the road, so it is taken as horizontal: g loses its component along it,
// and the velocity along it is the window's first velocity plus the IMU's change of velocity.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "common/sensor_data.h"
#include "estimator/imu/imu_noise.h"
#include "estimator/imu/nav_state.h"
#include "estimator/mapping/feature_cloud.h"

namespace galio {

class MovingStart {
 public:
  struct Frame {
    NavState state;
    FeatureCloud map_features;  // body frame
    // The revolution's registration left these world-frame unit directions open.
    std::vector<Eigen::Vector3d> degenerate_translation;
  };
  struct Levelled {
    Eigen::Isometry3d T_fix;  // x_levelled = T_fix x: a rotation about the origin
    // The last revolution's state, levelled, with the LiDAR's velocity and zero biases.
    NavState state;
    std::vector<Frame> frames;  // every revolution collected, levelled
  };

  // Collects the first revolution's state and map features, and `revolutions` more after it.
  void Start(int revolutions, const NavState& state, const FeatureCloud& map_features);
  bool collecting() const { return left_ > 0; }
  // One more LiDAR-only revolution; true when it was the last to collect. imu_gap: the IMU has
  // a gap too long to bridge here between the revolution before and this one; inside the
  // gravity window that restarts the window at the revolution before (restarted()), so
  // `revolutions` more are collected from there.
  // degenerate_translation: the directions the revolution's registration could not observe.
  bool Add(const NavState& state, const FeatureCloud& map_features, bool imu_gap = false,
           std::vector<Eigen::Vector3d> degenerate_translation = {});
  bool restarted() const { return restarted_; }  // by the last Add
  // Gravity from the revolutions collected and the IMU over them; starts over.
  Levelled Finish(const std::vector<ImuSample>& imu, const ImuNoiseConfig& noise);

 private:
  // The directions along the road the window's registrations left open, orthonormal; at most
  // two (a flat open place: only the ground seen).
  std::vector<Eigen::Vector3d> OpenDirections() const;

  std::vector<Frame> frames_;
  int revolutions_ = 0;  // as given to Start
  size_t first_ = 0;     // the gravity window's first frame (a velocity's left neighbour)
  int left_ = 0;         // revolutions still to collect
  bool restarted_ = false;
};

}  // namespace galio
