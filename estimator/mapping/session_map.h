// The map that outlives a run: the keyframes a later session relocalises and tracks in, the
// pose graph that ties them together (within a session and between sessions), the
// georeference, and what each session contributed. Plain data; maps/map_store.h writes and
// reads it (docs/formats.md, "A saved map").
//
// Frames: the map frame is the local ENU of `origin` as the map's sessions estimated it
// (T_enu_map is identity when one session built it); a keyframe's pose is the IMU's in it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "common/map_cloud.h"
#include "estimator/mapping/feature_cloud.h"

namespace galio {

struct MapKeyframe {
  int id = 0;       // unique in the map, increasing in each session
  int session = 0;  // MapSession::id
  double t = 0;     // [s] in its session's dataset time
  Eigen::Isometry3d T_map_imu = Eigen::Isometry3d::Identity();
  FeatureCloud features_imu;  // de-skewed edges, surfaces and ground in the IMU frame at t
};

// A constraint of the map's pose graph between two keyframes: T_a_b = T_map_a^-1 T_map_b.
struct MapEdge {
  enum class Kind { kOdometry, kLoop, kInterSession };
  Kind kind = Kind::kOdometry;
  int a = 0, b = 0;  // keyframe ids
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();
  // Standard deviations: translation in a's frame [m], then rotation [rad].
  Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Constant(0.1);
};

// One GNSS fix a session used or judged, for the georeference's joint estimate.
struct MapFix {
  int session = 0;
  double t = 0;                                           // [s] session time
  Eigen::Vector3d antenna_enu = Eigen::Vector3d::Zero();  // [m] in the map's ENU frame
  // [m] where the session's estimate put the antenna at t, in the map frame: the fix's
  // residual from the map is what the georeference is estimated from (georeference.h).
  Eigen::Vector3d antenna_map = Eigen::Vector3d::Zero();
  double sigma_h_m = 0, sigma_v_m = 0;  // the receiver's claimed sigmas [m]
  bool used = false;                    // accepted by the session's graph
};

struct MapSession {
  int id = 0;
  std::string start_time_utc;  // of its dataset time 0, ISO 8601
  std::string dataset;         // where it came from (a folder, a bag), as given
  std::string galio_version;
  // The session's receiver error as the georeference sees it: the common offset of its fixes
  // from the map [m, ENU] and that offset's standard deviation per axis.
  Eigen::Vector3d gps_offset_enu_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d gps_offset_sigma_m = Eigen::Vector3d::Constant(-1);  // < 0: not estimated
};

struct Georeference {
  // False: the map is in its first session's odometry frame (a run without GPS, or one the
  // fixes never aligned); the origin is then only where the dataset said it started.
  bool georeferenced = false;
  double latitude_deg = 0, longitude_deg = 0, altitude_m = 0;  // the ENU origin (WGS84)
  Eigen::Isometry3d T_enu_map = Eigen::Isometry3d::Identity();
  // The map frame's position uncertainty in ENU [m] per axis (< 0: unknown).
  Eigen::Vector3d sigma_enu_m = Eigen::Vector3d::Constant(-1);
};

struct SessionMap {
  Georeference georeference;
  std::vector<MapSession> sessions;
  std::vector<MapKeyframe> keyframes;
  std::vector<MapEdge> edges;
  std::vector<MapFix> fixes;
  MapCloud dense;  // the de-skewed scans' map (map.pcd), in the map frame
};

inline const char* MapEdgeKindName(MapEdge::Kind k) {
  switch (k) {
    case MapEdge::Kind::kOdometry:
      return "odometry";
    case MapEdge::Kind::kLoop:
      return "loop";
    case MapEdge::Kind::kInterSession:
      return "inter_session";
  }
  return "unknown";
}

}  // namespace galio
