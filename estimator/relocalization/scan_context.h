// Scan Context (Kim and Kim, IROS 2018): a place descriptor of one scan that does not depend on
// the vehicle's heading. The points, levelled with the IMU's gravity, are binned in polar
// coordinates around the sensor (rings of range, sectors of azimuth); each bin keeps the
// height of its highest point. Two scans of one place give the same matrix up to a circular
// shift of its columns, and the shift that matches them is their heading difference.
//
// Why this one: the road scenes galio drives are 2.5-D (walls, containers, poles standing on
// a road), which is what a height map in polar bins captures; it needs no training and costs
// a few microseconds to compare. Its weakness is a start displaced sideways by metres (the
// rings' content moves): the keyframes every 2 m and the registration's wide gates cover that.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <utility>

#include "estimator/mapping/feature_cloud.h"
#include "evaluation/reference_frames.h"

namespace galio {

struct ScanContextConfig {
  int rings = 20;                // range bins out to max_range_m [-]
  int sectors = 60;              // azimuth bins (6 degrees) [-]
  double max_range_m = 60.0;     // farther points are left out [m]
  double sensor_height_m = 2.0;  // added to heights so the road (below the sensor) is > 0 [m]

  template <class V>
  void VisitParams(V& v) {
    v.Int("rings", &rings, "", 4, 200, "range bins of the place descriptor");
    v.Int("sectors", &sectors, "", 8, 720, "azimuth bins of the place descriptor");
    v.Double("max_range_m", &max_range_m, "m", 5, 500, "points farther away are left out");
    v.Double("sensor_height_m", &sensor_height_m, "m", 0, 20,
             "added to the points' heights, so that the road counts as occupied");
  }
};

// rings x sectors; 0 where no point fell.
using ScanContext = Eigen::MatrixXf;

// The descriptor of features given in the IMU frame; R_level_imu turns the IMU frame into a
// gravity-levelled frame with the IMU's heading (roll and pitch removed, yaw kept).
ScanContext DescribePlace(const FeatureCloud& features_imu, const Eigen::Matrix3d& R_level_imu,
                          const ScanContextConfig& config);

// Mean over the columns both occupy of the cosine distance (0 alike, 1 unrelated) at the best
// circular shift k of b's columns: column j of a matches column j + k of b. The heading of a is
// then b's plus k sectors. Returns {distance, k}; distance 1 when nothing overlaps.
std::pair<double, int> PlaceDistance(const ScanContext& a, const ScanContext& b);

// R_world_imu without its heading: the gravity-levelled frame's rotation from the IMU.
Eigen::Matrix3d Levelled(const Eigen::Matrix3d& R_world_imu);

}  // namespace galio
