#include "apps/map_locate.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "apps/config_loading.h"
#include "apps/gps_input.h"
#include "apps/input_boundary.h"
#include "apps/map_truth.h"
#include "common/local_enu.h"
#include "common/params.h"
#include "common/stopwatch.h"
#include "common/units.h"
#include "drivers/dataset/dataset_reader.h"
#include "drivers/files/atomic_file.h"
#include "drivers/files/tum_io.h"
#include "estimator/estimator.h"
#include "estimator/relocalization/query_accumulator.h"
#include "estimator/relocalization/relocalization_confirmer.h"
#include "estimator/relocalization/relocalizer.h"
#include "evaluation/alignment.h"
#include "evaluation/trajectory_metrics.h"
#include "maps/map_store.h"

namespace galio {
namespace {

struct LocateOptions {
  std::string map_dir, dataset, out, config_file;
  std::vector<std::string> sets;
  int every = 10;
  bool gps_prior = false;
  bool check_truth = false;
  double duration_s = 0;
  double wrong_m = 1.0, wrong_deg = 2.0;
};

// Simulated data only: the map frame against the simulator's world (map_truth.h), so that
// each attempt can be judged against DATASET's own truth.
struct TruthCheck {
  Eigen::Isometry3d T_map_world = Eigen::Isometry3d::Identity();
  Trajectory truth;  // DATASET's
};

TruthCheck LoadTruthCheck(const SessionMap& map, const DatasetReader& dataset) {
  TruthCheck c;
  c.T_map_world = ReadingInput([&] { return AlignMapToTruth(map); }).T_map_world;
  c.truth = ReadingInput([&] { return ReadTum(dataset.Path("ground_truth.tum")); });
  return c;
}

// A found pose's error against the truth in the map frame: [m], [deg].
std::pair<double, double> TruthError(const TruthCheck& c, double t, const Eigen::Isometry3d& T) {
  const AssociatedPoses at = AssociateByTime(c.truth, {{t, Eigen::Isometry3d::Identity()}}, 0.01);
  if (at.t.empty()) return {std::nan(""), std::nan("")};
  const Eigen::Isometry3d d = (c.T_map_world * at.T_world_truth[0]).inverse() * T;
  return {d.translation().norm(), RadToDeg(Eigen::AngleAxisd(d.rotation()).angle())};
}

// The horizontal position of the newest fix at or before t in the map's ENU frame.
class FixPrior {
 public:
  FixPrior(const GpsInput& gps, const Georeference& g)
      : fixes_(gps.fixes), enu_(g.latitude_deg, g.longitude_deg, g.altitude_m) {}
  std::optional<Eigen::Vector2d> At(double t) {
    while (next_ < fixes_.size() && fixes_[next_].t <= t) {
      const GnssFix& f = fixes_[next_++];
      if (f.quality > 0) {
        latest_ =
            enu_.ToEnu(f.latitude, f.longitude, f.altitude_msl + f.geoid_separation).head<2>();
      }
    }
    return latest_;
  }

 private:
  const std::vector<GnssFix>& fixes_;
  LocalEnu enu_;
  size_t next_ = 0;
  std::optional<Eigen::Vector2d> latest_;
};

std::string Row(double t, const RelocalizationResult& r, bool taken, double ms,
                std::pair<double, double> error) {
  const Eigen::Quaterniond q(r.T_map_imu.rotation());
  const Eigen::Vector3d p = r.T_map_imu.translation();
  char text[400];
  std::snprintf(text, sizeof(text),
                "%.6f,%s,%d,%.4f,%.4f,%.4f,%.7f,%.7f,%.7f,%.7f,%d,%d,%.3f,%.3f,%.1f,%.4f,%.3f\n", t,
                RelocalizationOutcomeName(r.outcome), taken ? 1 : 0, p.x(), p.y(), p.z(), q.x(),
                q.y(), q.z(), q.w(), r.candidates, r.verified, r.descriptor_distance,
                r.match_fraction, ms, error.first, error.second);
  return text;
}

void PrintLocateSummary(const LocateOptions& o, int confirmations, int found, int attempts,
                        int taken, std::optional<double> first_taken, std::optional<double> first_t,
                        bool checked, int wrong_taken, int wrong_found) {
  std::fprintf(stderr,
               "locate: %d of %d attempts found the vehicle in %s, %d taken (after %d in a row "
               "agreed)",
               found, attempts, o.map_dir.c_str(), taken, confirmations);
  if (first_taken && first_t) {
    std::fprintf(stderr, "; taken first at t = %.1f s, %.1f s after the first revolution\n",
                 *first_taken, *first_taken - *first_t);
  } else {
    std::fprintf(stderr, "; never taken\n");
  }
  if (checked) {
    std::fprintf(stderr,
                 "locate: %d taken wrong, %d found wrong (more than %.2f m or %.2f deg from the "
                 "truth)\n",
                 wrong_taken, wrong_found, o.wrong_m, o.wrong_deg);
  }
}

void RunLocate(const LocateOptions& o) {
  if (o.every < 1) throw ConfigError("--every must be at least 1");
  EstimatorConfig config;
  ParamSet params = ParamSet::Of(&config);
  LoadParams(o.config_file, o.sets, &params);
  const SessionMap map = ReadSessionMap(o.map_dir);
  if (map.keyframes.empty()) throw InputError("map '" + o.map_dir + "': no keyframes");
  const DatasetReader dataset = ReadingInput([&] { return DatasetReader(o.dataset); });
  std::optional<GpsInput> gps;
  std::optional<FixPrior> prior;
  if (o.gps_prior) {
    if (!map.georeference.georeferenced) {
      throw ConfigError("--gps-prior: map '" + o.map_dir + "' is not georeferenced");
    }
    gps = ReadingInput([&] { return ReadGpsInput(dataset); });
    prior.emplace(*gps, map.georeference);
  }
  const Relocalizer relocalizer(map.keyframes, config.relocalization);
  Estimator estimator(config, dataset.info().T_imu_lidar);
  std::string csv =
      "t,outcome,taken,x,y,z,qx,qy,qz,qw,candidates,verified,descriptor_distance,match_fraction,"
      "ms,error_m,error_deg\n";
  std::optional<TruthCheck> check;
  if (o.check_truth) check = LoadTruthCheck(map, dataset);
  RelocalizationConfirmer confirmer(config.relocalization);
  QueryAccumulator query(config.relocalization.query_revolutions);
  int attempts = 0, found = 0, taken = 0, wrong_found = 0, wrong_taken = 0;
  std::optional<double> first_taken, first_t;
  size_t next_imu = 0;
  const auto& imu = dataset.imu();
  for (size_t i = 0; i < dataset.scans().size(); ++i) {
    const LidarScan scan = ReadingInput([&] { return dataset.LoadScan(i); });
    if (o.duration_s > 0 && scan.t_end > o.duration_s) break;
    while (next_imu < imu.size() && (next_imu == 0 || imu[next_imu - 1].t < scan.t_end)) {
      estimator.AddImu(imu[next_imu++]);
    }
    const std::optional<ScanEstimate> e = estimator.AddScan(scan);
    if (!e) continue;
    if (e->frame_change) {
      confirmer.TransformOdometry(*e->frame_change);
      query.TransformOdometry(*e->frame_change);
    }
    query.Add(estimator.last_map_features(), e->state.T_world_imu);
    if (!first_t) first_t = e->t;
    if (static_cast<int>(i) % o.every != 0) continue;
    const auto start = WallClock::now();
    const RelocalizationResult r = relocalizer.Relocalize(
        query.Query(), e->state.T_world_imu.rotation(), prior ? prior->At(e->t) : std::nullopt);
    const double ms = SecondsSince(start) * 1e3;
    ++attempts;
    const bool is_taken = confirmer.Add(r, e->state.T_world_imu).has_value();
    std::pair<double, double> error{std::nan(""), std::nan("")};
    if (r.outcome == RelocalizationOutcome::kFound) {
      ++found;
      taken += is_taken;
      if (is_taken && !first_taken) first_taken = e->t;
      if (check) {
        error = TruthError(*check, e->t, r.T_map_imu);
        const bool wrong = !(error.first <= o.wrong_m && error.second <= o.wrong_deg);
        wrong_found += wrong;
        wrong_taken += wrong && is_taken;
      }
    }
    csv += Row(e->t, r, is_taken, ms, error);
  }
  if (!o.out.empty()) {
    WriteFileAtomically(o.out, [&](std::ostream& out) { out << csv; });
  } else {
    std::fwrite(csv.data(), 1, csv.size(), stdout);
  }
  PrintLocateSummary(o, config.relocalization.confirmations, found, attempts, taken, first_taken,
                     first_t, check.has_value(), wrong_taken, wrong_found);
}

}  // namespace

void AddMapLocateCommand(CLI::App* map_command) {
  auto o = std::make_shared<LocateOptions>();
  CLI::App* cmd = map_command->add_subcommand(
      "locate", "Relocalise a recording in the map without a pose guess (one CSV row per try)");
  cmd->add_option("MAPDIR", o->map_dir, "a saved map (RUN/map)")->required();
  cmd->add_option("DATASET", o->dataset, "a dataset folder")->required();
  cmd->add_option("--every", o->every, "try every this many revolutions")->capture_default_str();
  cmd->add_flag("--gps-prior", o->gps_prior, "search near the receiver's latest fix");
  cmd->add_option("--duration", o->duration_s, "only the first this many seconds (0: all)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", o->out, "CSV file to write (default: stdout)");
  cmd->add_flag("--check-truth", o->check_truth,
                "simulated data: judge each attempt against the ground truth (the map's first "
                "session's dataset must be where map.yaml says)");
  cmd->add_option("--config", o->config_file, "estimator parameters (YAML)");
  cmd->add_option("--set", o->sets,
                  "estimator parameter KEY=VALUE (relocalization.*, as galio estimate takes them)");
  cmd->callback([o] { RunLocate(*o); });
}

}  // namespace galio
