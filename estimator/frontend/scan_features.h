// What the LiDAR front end hands to the rest of the estimator: the LOAM features of one scan,
// the road points and the road plane. Points stay in the LiDAR frame exactly as measured (not
// de-skewed): each keeps its own firing time so the de-skew step can move it later.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace galio {

struct FeaturePoint {
  Eigen::Vector3f p = Eigen::Vector3f::Zero();  // LiDAR frame, as measured [m]
  float time = 0;                               // [s] since the scan's first firing
  uint16_t ring = 0;                            // 0 = lowest laser
  float curvature = -1;  // LOAM smoothness c (dimensionless); negative: not computed
};

// The road plane in the LiDAR frame: a point p lies on it when normal . p + offset = 0, and
// normal . p + offset is the signed height of p above the road. The normal points up (away
// from the road, towards the sensor), so offset is the height of the LiDAR origin above it.
struct GroundPlane {
  bool valid = false;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;  // [m]
  int inliers = 0;    // candidate ground points within the inlier band of the plane
};

// Counts and wall-clock times of one call; times are measured, not estimated.
struct FrontendStats {
  int input_points = 0;       // points in the scan
  int image_points = 0;       // points placed in the range image
  int rejected_points = 0;    // non-finite, out of range, or in an occupied image cell
  int ground_candidates = 0;  // points passing the column-wise ground test
  double image_ms = 0;        // range image build [ms]
  double ground_ms = 0;       // ground segmentation and plane fit [ms]
  double features_ms = 0;     // smoothness, selection and voxel filter [ms]
  double total_ms = 0;        // whole extraction [ms]
};

struct ScanFeatures {
  double t_start = 0;  // [s] dataset time of the scan's first firing: FeaturePoint::time is
                       // relative to this
  double t_end = 0;    // [s] dataset time of the scan's last firing
  std::vector<FeaturePoint> edges;  // sharp points: largest smoothness, never ground
  // One return per ring crossing a narrow standing object (narrow_objects.h), matched to a
  // vertical line; the map keeps them with the edges.
  std::vector<FeaturePoint> poles;
  std::vector<FeaturePoint> surfaces;  // flat points off the ground: smallest smoothness
  // All non-ground points that are not edge-like, one per voxel (the measured point nearest
  // the voxel's centroid, so each keeps a true firing time): the "less flat" set for the map.
  std::vector<FeaturePoint> surfaces_less_flat;
  std::vector<FeaturePoint> ground;  // points on the fitted road plane
  GroundPlane ground_plane;
  FrontendStats stats;

  void Clear() {
    edges.clear();
    poles.clear();
    surfaces.clear();
    surfaces_less_flat.clear();
    ground.clear();
    ground_plane = GroundPlane();
    stats = FrontendStats();
  }
};

}  // namespace galio
