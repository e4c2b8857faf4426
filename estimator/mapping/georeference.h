// The georeference of a saved map from every session's fixes jointly.
//
// A low-cost receiver's error wanders over minutes: within one session its fixes share a
// common offset of 1-8 m (ci/bench-gps-floor.sh) that no single-session estimator can tell
// from where the vehicle really was. Sessions hours or days apart have independent offsets.
// The model, per session s and fix i, in ENU:
//
//   antenna_enu_si = T_enu_map antenna_map_si + b_s + n_si,   b_s ~ N(0, offset_sigma^2),
//
// antenna_map_si the session's estimate of its antenna in the map frame (consistent across
// sessions to centimetres: the LiDAR's job), b_s the session's common offset, n_si the fix's
// own noise. T_enu_map is estimated as a translation (horizontal unless estimate_vertical): the
// map's heading comes from the first session's GPS-aligned drive (hundredths of a degree over a
// kilometre), its offset is what the receivers cannot agree on. Each session's robust mean residual
// m_s (the median of its fixes per axis) is then t + b_s + noise, so t is their weighted mean, with
// weights 1 / (offset_sigma^2 + sigma_m_s^2), and its uncertainty falls as 1 / sqrt(sessions). Each
// session's offset is what is left of its mean residual.
#pragma once

#include <Eigen/Core>

#include "estimator/mapping/session_map.h"

namespace galio {

struct GeoreferenceConfig {
  // The spread of a session's common offset [m]: NEO-M8N, open sky to industrial streets.
  double offset_sigma_h_m = 2.5;
  double offset_sigma_v_m = 4.0;
  int min_fixes = 10;  // a session with fewer fixes does not count [-]
  // The map's heights come from the road under the start (the dataset's declared origin) and
  // the LiDAR, a receiver's from its poorest axis: on the simulated industrial route the
  // fixes' heights sit 9 m off the map's in every session. Off: the vertical is left as the
  // first session made it.
  bool estimate_vertical = false;

  template <class V>
  void VisitParams(V& v) {
    v.Double("offset_sigma_h_m", &offset_sigma_h_m, "m", 0.01, 1000,
             "spread of one session's common GNSS offset, horizontally");
    v.Double("offset_sigma_v_m", &offset_sigma_v_m, "m", 0.01, 1000, "the same vertically");
    v.Int("min_fixes", &min_fixes, "", 1, 1000000,
          "fixes a session needs to count in the georeference");
    v.Bool("estimate_vertical", &estimate_vertical,
           "correct the map's height from the fixes too (off: the first session's stands)");
  }
};

struct GeoreferenceReport {
  int sessions = 0;                                        // that counted
  Eigen::Vector3d correction_m = Eigen::Vector3d::Zero();  // T_enu_map's translation [m]
  Eigen::Vector3d sigma_m = Eigen::Vector3d::Constant(-1);
  // The sessions' mean residuals' spread about the estimate [m] (0 for one session): how
  // far the receivers disagree, beside the model's offset_sigma.
  Eigen::Vector3d spread_m = Eigen::Vector3d::Zero();
};

// Sets map->georeference.T_enu_map (translation; the rotation is kept), sigma_enu_m and each
// session's gps_offset_enu_m and gps_offset_sigma_m from map->fixes. A map without fixes or
// not georeferenced is left as it is (sessions = 0).
GeoreferenceReport EstimateGeoreference(const GeoreferenceConfig& config, SessionMap* map);

}  // namespace galio
