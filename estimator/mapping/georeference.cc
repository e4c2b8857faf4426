#include "estimator/mapping/georeference.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "common/config_check.h"

namespace galio {
namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A session's residuals: their median per axis and that median's standard error. The fixes of
// one session are correlated over minutes, so the error is taken over 30 s blocks, not fixes.
struct SessionResidual {
  Eigen::Vector3d median = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();
};

SessionResidual Residual(const std::vector<const MapFix*>& fixes,
                         const Eigen::Isometry3d& T_enu_map_rotation_only) {
  SessionResidual r;
  std::vector<double> axis[3];
  for (const MapFix* f : fixes) {
    const Eigen::Vector3d d = f->antenna_enu - T_enu_map_rotation_only * f->antenna_map;
    for (int k = 0; k < 3; ++k) axis[k].push_back(d[k]);
  }
  const double span_s = fixes.back()->t - fixes.front()->t;
  const double blocks = std::max(1.0, span_s / 30.0);
  for (int k = 0; k < 3; ++k) {
    r.median[k] = Median(axis[k]);
    std::vector<double> dev;
    for (double x : axis[k]) dev.push_back(std::abs(x - r.median[k]));
    const double sd = 1.4826 * Median(dev);        // robust against the fixes judged wrong
    r.sigma[k] = 1.2533 * sd / std::sqrt(blocks);  // the median's standard error
  }
  return r;
}

}  // namespace

GeoreferenceReport EstimateGeoreference(const GeoreferenceConfig& config, SessionMap* map) {
  CheckConfigRanges(config, "GeoreferenceConfig");
  GeoreferenceReport report;
  if (!map->georeference.georeferenced) return report;
  std::map<int, std::vector<const MapFix*>> by_session;
  for (const MapFix& f : map->fixes) by_session[f.session].push_back(&f);
  Eigen::Isometry3d R_only = Eigen::Isometry3d::Identity();
  R_only.linear() = map->georeference.T_enu_map.linear();
  const Eigen::Vector3d offset_var(config.offset_sigma_h_m * config.offset_sigma_h_m,
                                   config.offset_sigma_h_m * config.offset_sigma_h_m,
                                   config.offset_sigma_v_m * config.offset_sigma_v_m);
  std::map<int, SessionResidual> residuals;
  Eigen::Vector3d sum_w = Eigen::Vector3d::Zero(), sum_wm = Eigen::Vector3d::Zero();
  for (auto& [session, fixes] : by_session) {
    if (static_cast<int>(fixes.size()) < config.min_fixes) continue;
    std::sort(fixes.begin(), fixes.end(),
              [](const MapFix* a, const MapFix* b) { return a->t < b->t; });
    const SessionResidual r = Residual(fixes, R_only);
    residuals[session] = r;
    const Eigen::Vector3d w = (offset_var + r.sigma.cwiseAbs2()).cwiseInverse();
    sum_w += w;
    sum_wm += w.cwiseProduct(r.median);
  }
  report.sessions = static_cast<int>(residuals.size());
  if (report.sessions == 0) return report;
  Eigen::Vector3d t = sum_wm.cwiseQuotient(sum_w);
  report.sigma_m = sum_w.cwiseInverse().cwiseSqrt();
  if (!config.estimate_vertical) {
    t.z() = map->georeference.T_enu_map.translation().z();
    report.sigma_m.z() = -1;
  }
  report.correction_m = t;
  Eigen::Vector3d spread = Eigen::Vector3d::Zero();
  for (const auto& [session, r] : residuals) spread += (r.median - t).cwiseAbs2();
  if (report.sessions > 1) report.spread_m = (spread / (report.sessions - 1)).cwiseSqrt();
  if (!config.estimate_vertical) report.spread_m.z() = 0;
  map->georeference.T_enu_map.translation() = t;
  map->georeference.sigma_enu_m = report.sigma_m;
  for (MapSession& s : map->sessions) {
    const auto it = residuals.find(s.id);
    if (it == residuals.end()) {
      s.gps_offset_sigma_m = Eigen::Vector3d::Constant(-1);
      continue;
    }
    // The offset's posterior: the session's residual less the map's, shrunk toward zero by
    // the prior, with the map's own uncertainty added.
    const Eigen::Vector3d var_r =
        it->second.sigma.cwiseAbs2() + report.sigma_m.cwiseMax(0).cwiseAbs2();
    const Eigen::Vector3d gain = offset_var.cwiseQuotient(offset_var + var_r);
    s.gps_offset_enu_m = gain.cwiseProduct(it->second.median - t);
    s.gps_offset_sigma_m = gain.cwiseProduct(var_r).cwiseSqrt();
    if (!config.estimate_vertical) {  // the vertical residual is the height datum's, not b_s
      s.gps_offset_enu_m.z() = 0;
      s.gps_offset_sigma_m.z() = -1;
    }
  }
  return report;
}

}  // namespace galio
