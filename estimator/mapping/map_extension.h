// Adding to a saved map: a new session localised in it (`galio estimate --map --extend`), or
// another map brought into its frame (`galio map merge`).
//
// The addition comes as a map of its own already in the map's frame: its keyframes at their
// map poses, its edges, its fixes (antenna_map in the map frame). What is kept of it:
//  - keyframes of places the map lacks; one within duplicate_distance_m of a keyframe the map
//    has is the same place seen again, and is dropped rather than piled up (the map's own
//    keyframe already serves relocalisation and tracking there);
//  - its odometry edges, chained through the dropped keyframes so that the kept ones stay
//    linked in order; its loop edges between kept keyframes;
//  - an inter-session edge from each kept keyframe to the map's nearest one within
//    inter_session_radius_m: the two poses were both registered in the one map frame, so
//    their relative pose is a measurement of how the sessions fit together;
//  - its sessions (new ids), its fixes, and the points of its dense map in voxels the map's
//    dense map has no point in.
// Then the georeference is estimated again from every session's fixes (georeference.h).
#pragma once

#include <vector>

#include "estimator/mapping/georeference.h"
#include "estimator/mapping/session_map.h"

namespace galio {

struct MapExtensionConfig {
  double duplicate_distance_m = 1.5;     // a keyframe this close to the map's is dropped [m]
  double inter_session_radius_m = 10.0;  // inter-session edges reach this far [m]
  // The edge's standard deviations: both poses are registrations in the one map, each good
  // to a centimetre or two; a keyframe whose own registration was rejected leans on the
  // odometry from the last one that was, a few centimetres more.
  double inter_session_sigma_m = 0.03;     // [m]
  double inter_session_sigma_deg = 0.2;    // [deg]
  double unregistered_sigma_factor = 3.0;  // [-] for a keyframe not registered itself
  double dense_voxel_m = 0.2;              // the dense map's duplicate test [m]
  GeoreferenceConfig georeference;

  template <class V>
  void VisitParams(V& v) {
    v.Double("duplicate_distance_m", &duplicate_distance_m, "m", 0, 100,
             "a new keyframe this close to one of the map's is the same place: dropped");
    v.Double("inter_session_radius_m", &inter_session_radius_m, "m", 0, 1000,
             "a kept keyframe is tied to the map's nearest keyframe within this");
    v.Double("inter_session_sigma_m", &inter_session_sigma_m, "m", 1e-4, 10,
             "translation sigma of an inter-session edge");
    v.Double("inter_session_sigma_deg", &inter_session_sigma_deg, "deg", 1e-4, 90,
             "rotation sigma of an inter-session edge");
    v.Double("unregistered_sigma_factor", &unregistered_sigma_factor, "", 1, 1000,
             "those sigmas times this for a keyframe whose map registration was rejected");
    v.Double("dense_voxel_m", &dense_voxel_m, "m", 0.01, 10,
             "a new dense point in a voxel of this size the map has points in is dropped");
    v.Group("georeference", &georeference);
  }
};

struct MapExtensionReport {
  std::vector<int> sessions;  // the addition's sessions' ids in the map
  int keyframes_added = 0, duplicates = 0;
  int inter_session_edges = 0, edges_added = 0;
  size_t dense_added = 0;
  GeoreferenceReport georeference;
};

// `registered[k]`: whether addition.keyframes[k]'s pose came from a registration against the
// map (empty: all did). Throws ConfigError for a bad configuration, std::invalid_argument when
// `registered` has another size than the addition's keyframes.
MapExtensionReport ExtendMap(const SessionMap& addition, const std::vector<bool>& registered,
                             const MapExtensionConfig& config, SessionMap* map);

}  // namespace galio
