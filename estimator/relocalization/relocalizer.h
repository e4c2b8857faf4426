// Global relocalisation: where in a saved map is the vehicle, with no pose guess (or with a
// GPS position as a prior)? Place recognition proposes, registration verifies, and a wrong
// candidate is rejected rather than taken:
//  - every keyframe of the map has its Scan Context (scan_context.h), computed once;
//  - a revolution's descriptor is compared with all of them (or, with a prior, with those
//    within prior_radius_m of it); the `candidates` nearest under max_descriptor_distance are
//    tried, each from the keyframe's position and the heading the descriptor's shift gives;
//  - each is registered against a submap of its keyframe and submap_keyframes neighbours of
//    the same session (coarse gates, then fine, as loop closure does) and verified: converged,
//    every direction fixed to min_sigma_m, enough matches, a low mean cost, moved from the
//    guess by less than max_correction_m / max_correction_deg;
//  - the verified candidate that matches the largest share of the revolution's features wins,
//    unless another one somewhere else (more than ambiguity_m away) matches nearly as much
//    (within rival_margin): a place that looks like another is ambiguous, and the answer is
//    "not yet" (the caller drives on and tries again).
//
//   Relocalizer relocalizer(map.keyframes, config.relocalization);
//   RelocalizationResult r = relocalizer.Relocalize(features_imu, T_odom_imu.rotation());
//   if (r.outcome == RelocalizationOutcome::kFound) T_map_odom = r.T_map_imu *
//   T_odom_imu.inverse();
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "estimator/loop/loop_closer.h"
#include "estimator/mapping/session_map.h"
#include "estimator/registration/scan_to_map.h"
#include "estimator/relocalization/scan_context.h"

namespace galio {

struct RelocalizationConfig {
  ScanContextConfig descriptor;
  int candidates = 6;                     // places registered per attempt at most [-]
  double max_descriptor_distance = 0.45;  // farther descriptors are not candidates [-]
  double prior_radius_m = 30;             // with a position prior: keyframes within this [m]
  // The candidate's submap: the keyframes within submap_radius_m of it, of any session and
  // any pass (at the start of a closed route, its end), nearest first, none within
  // submap_spacing_m of one taken, at most 2 submap_keyframes + 1. By index, as loop closure
  // takes them, the map's first keyframe had half a submap, and on the harbor a look-alike
  // stack 10 m on matched 0.72 against its 0.65: taken 10 m wrong.
  int submap_keyframes = 8;       // [-]
  double submap_radius_m = 20.0;  // [m]
  double submap_spacing_m = 1.0;  // [m]
  int max_query_surfaces = 1500;  // the revolution's features thinned to this [-]
  int max_query_ground = 600;
  double min_sigma_m = 0.05;  // verification, as loop closure's [m]
  // The place that explains the most of the revolution wins: at the right place 0.8-0.95 of
  // the features match on the block, at a look-alike stretch of street 0.6-0.78 (with a
  // mean cost no higher: cost does not tell them apart, the share matched does).
  double min_match_fraction = 0.8;  // [-]
  // With a position prior the search is local (prior_radius_m), and on the open harbor the
  // right place matches only 0.76-0.79 (the quay's far returns lie beyond the submap), a
  // place 10 m along the quay's repeated container stacks 0.60-0.61.
  double min_match_fraction_with_prior = 0.7;  // [-]
  double rival_margin = 0.1;  // another place matching within this share: ambiguous
  // Taken once this many found attempts in a row agree (relocalization_confirmer.h).
  int confirmations = 3;
  // Revolutions a query holds (query_accumulator.h); 1: the newest alone. On the industrial
  // route's look-alike street 5 found one of four missed starts within 3 s, and 10 took a
  // wrong place on another (six attempts taken 40 m off): 1 until that is understood.
  int query_revolutions = 1;
  double agree_m = 0.5, agree_deg = 1.0;  // on T_map_odom, between consecutive ones
  int min_matches = 200;                  // [-]
  double max_mean_cost = 0.3;             // robust cost per match [-]
  double max_correction_m = 6.0;          // the guess is a keyframe up to a lane away [m]
  double max_correction_deg = 10.0;       // and a sector of the descriptor off [deg]
  double ambiguity_m = 2.0;               // two verified places farther apart: ambiguous [m]
  // With a position prior, a rival this much farther from it than the best place is no rival:
  // the prior's error (a fix's few metres and the map's georeference) is well inside, the
  // harbor's look-alike container stacks 10-16 m along the quay well outside.
  double prior_rival_margin_m = 8.0;
  ScanToMapConfig coarse_registration = LoopClosureConfig::CoarseRegistration();
  ScanToMapConfig registration = LoopClosureConfig::FineRegistration();
  VoxelMapConfig submap = LoopClosureConfig::Submap();

  template <class V>
  void VisitParams(V& v) {
    v.Group("descriptor", &descriptor);
    v.Int("candidates", &candidates, "", 1, 1000, "places registered per attempt at most");
    v.Double("max_descriptor_distance", &max_descriptor_distance, "", 0, 1,
             "places whose descriptor is farther are not candidates");
    v.Double("prior_radius_m", &prior_radius_m, "m", 1, 1e5,
             "with a position prior (GPS), keyframes within this distance of it");
    v.Int("submap_keyframes", &submap_keyframes, "", 0, 1000,
          "a candidate's submap holds at most twice this plus one keyframes");
    v.Double("submap_radius_m", &submap_radius_m, "m", 0.1, 1000,
             "keyframes within this distance of a candidate make its submap");
    v.Double("submap_spacing_m", &submap_spacing_m, "m", 0, 100,
             "a keyframe this close to one already in the submap is left out");
    v.Int("max_query_surfaces", &max_query_surfaces, "", 10, 1000000,
          "surface points of the revolution registered");
    v.Int("max_query_ground", &max_query_ground, "", 0, 1000000,
          "ground points of the revolution registered");
    v.Double("min_sigma_m", &min_sigma_m, "m", 1e-5, 10,
             "a verified place fixes every translation direction this well");
    v.Double("min_match_fraction", &min_match_fraction, "", 0, 1,
             "a verified place matches at least this fraction of the features");
    v.Double("min_match_fraction_with_prior", &min_match_fraction_with_prior, "", 0, 1,
             "the same when searching around a position prior (GPS)");
    v.Int("min_matches", &min_matches, "", 6, 1000000,
          "a verified place matches at least this many features");
    v.Double("max_mean_cost", &max_mean_cost, "", 0.01, 1000,
             "a verified place has at most this robust cost per match");
    v.Double("max_correction_m", &max_correction_m, "m", 0.01, 1000,
             "registration moved the candidate's guess at most this far");
    v.Double("max_correction_deg", &max_correction_deg, "deg", 0.01, 180,
             "and turned it at most this much");
    v.Double("ambiguity_m", &ambiguity_m, "m", 0.01, 1000,
             "two verified places farther apart than this make the answer ambiguous");
    v.Double("prior_rival_margin_m", &prior_rival_margin_m, "m", 0, 1e5,
             "with a position prior, a rival this much farther from it than the best is none");
    v.Double("rival_margin", &rival_margin, "", 0, 1,
             "a second place matching within this share of the best one's makes it ambiguous");
    v.Int("confirmations", &confirmations, "", 1, 100,
          "found attempts in a row that must agree before the place is taken");
    v.Int("query_revolutions", &query_revolutions, "", 1, 100,
          "revolutions a relocalisation query holds, carried by the odometry into the newest");
    v.Double("agree_m", &agree_m, "m", 0.001, 100,
             "consecutive attempts agree on the odometry frame's position to this");
    v.Double("agree_deg", &agree_deg, "deg", 0.001, 180, "and on its rotation to this");
    v.Group("coarse_registration", &coarse_registration);
    v.Group("registration", &registration);
    v.Group("submap", &submap);
  }
};

enum class RelocalizationOutcome {
  kFound,
  kNoCandidate,  // no keyframe's descriptor (near the prior) is close enough
  kUnverified,   // candidates, none of which registration verified
  kAmbiguous,    // verified at two places
};
const char* RelocalizationOutcomeName(RelocalizationOutcome o);

struct RelocalizationResult {
  RelocalizationOutcome outcome = RelocalizationOutcome::kNoCandidate;
  Eigen::Isometry3d T_map_imu = Eigen::Isometry3d::Identity();  // when found
  int keyframe = -1;               // the winning candidate's index in the map's keyframes
  double descriptor_distance = 1;  // of the winner (or the best candidate) [-]
  double mean_cost = 0;            // of the winner's registration
  double match_fraction = 0;       // of the revolution's features it matched
  int candidates = 0, verified = 0;
  // Every verified place with its registration's mean cost and match fraction (diagnostics).
  struct Place {
    Eigen::Isometry3d T_map_imu;
    double mean_cost, match_fraction;
  };
  std::vector<Place> places;
};

class Relocalizer {
 public:
  // `keyframes` must outlive the relocaliser. Throws ConfigError for a bad configuration.
  Relocalizer(const std::vector<MapKeyframe>& keyframes, const RelocalizationConfig& config);

  // One revolution's de-skewed features in the IMU frame and the IMU's attitude in any
  // gravity-aligned frame (only roll and pitch are used); prior: a horizontal position in the
  // map frame (a GPS fix) to search around.
  RelocalizationResult Relocalize(const FeatureCloud& features_imu,
                                  const Eigen::Matrix3d& R_gravity_imu,
                                  const std::optional<Eigen::Vector2d>& prior_xy = {}) const;

 private:
  struct Verified {
    Eigen::Isometry3d T_map_imu;
    double mean_cost;
    double match_fraction;
    int keyframe;
    double descriptor_distance;
  };
  // Another verified place (sorted best first) far from the best explains nearly as much.
  bool HasRival(const std::vector<Verified>& verified,
                const std::optional<Eigen::Vector2d>& prior_xy) const;
  // The keyframes of a candidate's submap (RelocalizationConfig::submap_radius_m).
  std::vector<int> SubmapKeyframes(int keyframe) const;
  std::optional<Verified> TryCandidate(int keyframe, int shift, double descriptor_distance,
                                       const FeatureCloud& query,
                                       const Eigen::Matrix3d& R_level_imu,
                                       double min_match_fraction) const;

  const std::vector<MapKeyframe>& keyframes_;
  RelocalizationConfig config_;
  std::vector<ScanContext> descriptors_;
  ScanToMap coarse_registration_, registration_;
};

}  // namespace galio
