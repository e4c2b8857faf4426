#include "apps/map_merge.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/config_loading.h"
#include "common/local_enu.h"
#include "common/params.h"
#include "common/units.h"
#include "estimator/estimator_config.h"
#include "estimator/mapping/map_extension.h"
#include "estimator/relocalization/relocalization_confirmer.h"
#include "estimator/relocalization/relocalizer.h"
#include "maps/map_store.h"

namespace galio {
namespace {

struct MergeOptions {
  std::string a, b, out, config_file;
  std::vector<std::string> sets;
  bool overwrite = false;
  int every = 5;
  int min_agreeing = 3;
};

// B's map frame in A's through the two georeferences, when both have one.
std::optional<Eigen::Isometry3d> GeoreferencedGuess(const SessionMap& a, const SessionMap& b) {
  const Georeference& ga = a.georeference;
  const Georeference& gb = b.georeference;
  if (!ga.georeferenced || !gb.georeferenced) return std::nullopt;
  const LocalEnu enu_a(ga.latitude_deg, ga.longitude_deg, ga.altitude_m);
  const LocalEnu enu_b(gb.latitude_deg, gb.longitude_deg, gb.altitude_m);
  // p_enuA = R_a (o_b + R_b^T p_enuB - o_a): both ENU frames are affine maps of ECEF.
  Eigen::Isometry3d T_enuA_enuB = Eigen::Isometry3d::Identity();
  T_enuA_enuB.linear() = enu_a.R_enu_ecef() * enu_b.R_enu_ecef().transpose();
  T_enuA_enuB.translation() = enu_a.R_enu_ecef() * (enu_b.origin_ecef() - enu_a.origin_ecef());
  return ga.T_enu_map.inverse() * T_enuA_enuB * gb.T_enu_map;
}

struct Alignment {
  Eigen::Isometry3d T_A_B = Eigen::Isometry3d::Identity();
  std::vector<bool> registered;  // per keyframe of B
  int tried = 0, found = 0, agreeing = 0;
};

std::optional<Alignment> AlignByPlaces(const SessionMap& a, const SessionMap& b,
                                       const std::optional<Eigen::Isometry3d>& guess,
                                       const RelocalizationConfig& config, const MergeOptions& o) {
  const Relocalizer relocalizer(a.keyframes, config);
  Alignment al;
  al.registered.assign(b.keyframes.size(), false);
  std::vector<std::pair<size_t, Eigen::Isometry3d>> found;  // keyframe of B, T_A_B
  for (size_t k = 0; k < b.keyframes.size(); k += o.every) {
    const MapKeyframe& f = b.keyframes[k];
    std::optional<Eigen::Vector2d> prior;
    if (guess) prior = (*guess * f.T_map_imu).translation().head<2>();
    ++al.tried;
    const RelocalizationResult r =
        relocalizer.Relocalize(f.features_imu, f.T_map_imu.rotation(), prior);
    if (r.outcome != RelocalizationOutcome::kFound) continue;
    found.push_back({k, r.T_map_imu * f.T_map_imu.inverse()});
  }
  al.found = static_cast<int>(found.size());
  // The largest agreeing set.
  std::vector<size_t> best;
  for (size_t i = 0; i < found.size(); ++i) {
    std::vector<size_t> set;
    for (size_t j = 0; j < found.size(); ++j) {
      if (FramesAgree(found[i].second, found[j].second, config)) set.push_back(j);
    }
    if (set.size() > best.size()) best = set;
  }
  al.agreeing = static_cast<int>(best.size());
  if (al.agreeing < o.min_agreeing) return std::nullopt;
  // Their mean, about the first of them (the spread is within agree_m, agree_deg).
  const Eigen::Isometry3d T0 = found[best.front()].second;
  Eigen::Vector3d dp = Eigen::Vector3d::Zero(), dr = Eigen::Vector3d::Zero();
  for (size_t j : best) {
    const Eigen::Isometry3d d = T0.inverse() * found[j].second;
    const Eigen::AngleAxisd aa(d.rotation());
    dp += d.translation();
    dr += aa.angle() * aa.axis();
    al.registered[found[j].first] = true;
  }
  dp /= best.size();
  dr /= best.size();
  Eigen::Isometry3d mean = Eigen::Isometry3d::Identity();
  if (dr.norm() > 0)
    mean.linear() = Eigen::AngleAxisd(dr.norm(), dr.normalized()).toRotationMatrix();
  mean.translation() = dp;
  al.T_A_B = T0 * mean;
  return al;
}

// B moved into A's frames: keyframes, fixes (map and ENU positions), dense map.
SessionMap Moved(const SessionMap& b, const Eigen::Isometry3d& T_A_B, const SessionMap& a) {
  SessionMap moved = b;
  for (MapKeyframe& k : moved.keyframes) k.T_map_imu = T_A_B * k.T_map_imu;
  std::optional<LocalEnu> enu_a, enu_b;
  if (a.georeference.georeferenced && b.georeference.georeferenced) {
    enu_a.emplace(a.georeference.latitude_deg, a.georeference.longitude_deg,
                  a.georeference.altitude_m);
    enu_b.emplace(b.georeference.latitude_deg, b.georeference.longitude_deg,
                  b.georeference.altitude_m);
  }
  moved.fixes.clear();
  for (MapFix f : b.fixes) {
    if (!enu_a) break;  // fixes in an ENU frame A does not share tell A nothing
    f.antenna_map = T_A_B * f.antenna_map;
    const Eigen::Vector3d lla = enu_b->ToGeodetic(f.antenna_enu);
    f.antenna_enu = enu_a->ToEnu(lla.x(), lla.y(), lla.z());
    moved.fixes.push_back(f);
  }
  TransformCloud(T_A_B, &moved.dense);
  return moved;
}

void RunMerge(const MergeOptions& o) {
  EstimatorConfig config;
  ParamSet params = ParamSet::Of(&config);
  LoadParams(o.config_file, o.sets, &params);
  if (o.every < 1) throw ConfigError("--every must be at least 1");
  if (o.min_agreeing < 1) throw ConfigError("--min-agreeing must be at least 1");
  namespace fs = std::filesystem;
  if (fs::exists(o.out) && !o.overwrite) {
    throw ConfigError("--out " + o.out + " exists (use --overwrite to replace it)");
  }
  const SessionMap a = ReadSessionMap(o.a);
  const SessionMap b = ReadSessionMap(o.b);
  if (a.keyframes.empty() || b.keyframes.empty()) {
    throw InputError("map '" + (a.keyframes.empty() ? o.a : o.b) + "': no keyframes");
  }
  const std::optional<Eigen::Isometry3d> guess = GeoreferencedGuess(a, b);
  std::optional<Alignment> al = AlignByPlaces(a, b, guess, config.relocalization, o);
  Alignment used;
  if (al) {
    used = *al;
    std::printf("merge: %d of %d keyframes of %s found in %s, %d agreeing\n", al->found, al->tried,
                o.b.c_str(), o.a.c_str(), al->agreeing);
  } else if (guess) {
    used.T_A_B = *guess;
    used.registered.assign(b.keyframes.size(), false);
    std::fprintf(stderr,
                 "merge: warning: no place of %s was found in %s; merged by their "
                 "georeferences alone (metres apart, as their receivers were)\n",
                 o.b.c_str(), o.a.c_str());
  } else {
    throw InputError("no place of map '" + o.b + "' was found in '" + o.a +
                     "', and the two are not both georeferenced: they cannot be merged");
  }
  if (guess) {
    const Eigen::Isometry3d d = guess->inverse() * used.T_A_B;
    std::printf("merge: B sits %.2f m and %.2f deg from where the georeferences put it\n",
                d.translation().norm(), RadToDeg(Eigen::AngleAxisd(d.rotation()).angle()));
  }
  SessionMap merged = a;
  const MapExtensionReport r =
      ExtendMap(Moved(b, used.T_A_B, a), used.registered, config.map_extension, &merged);
  // A map already there (A itself, merged in place) is replaced by a new generation, whole;
  // a folder that is not a map is refused (map_store.h).
  WriteSessionMap(o.out, merged);
  std::printf(
      "merge: %s: %zu sessions, %zu keyframes (%d of B's added, %d of places A had dropped), %d "
      "inter-session edges; georeference from %d sessions, sigma %.2f %.2f m\n",
      o.out.c_str(), merged.sessions.size(), merged.keyframes.size(), r.keyframes_added,
      r.duplicates, r.inter_session_edges, r.georeference.sessions, r.georeference.sigma_m.x(),
      r.georeference.sigma_m.y());
}

}  // namespace

void AddMapMergeCommand(CLI::App* map_command) {
  auto o = std::make_shared<MergeOptions>();
  CLI::App* cmd =
      map_command->add_subcommand("merge", "Merge map B into map A (in A's frame) as map C");
  cmd->add_option("A", o->a, "a saved map: the frame of the result")->required();
  cmd->add_option("B", o->b, "a saved map to add to it")->required();
  cmd->add_option("--out", o->out, "the merged map's folder")->required();
  cmd->add_flag("--overwrite", o->overwrite, "replace --out if it exists");
  cmd->add_option("--every", o->every, "relocalise every this many keyframes of B")
      ->capture_default_str();
  cmd->add_option("--min-agreeing", o->min_agreeing, "places found that must agree on where B sits")
      ->capture_default_str();
  cmd->add_option("--config", o->config_file, "estimator parameters (YAML)");
  cmd->add_option("--set", o->sets, "parameter KEY=VALUE (relocalization.*, map_extension.*)");
  cmd->callback([o] { RunMerge(*o); });
}

}  // namespace galio
