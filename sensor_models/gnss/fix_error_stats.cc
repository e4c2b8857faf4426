#include "sensor_models/gnss/fix_error_stats.h"

#include <algorithm>
#include <cmath>

namespace galio {
namespace {

// Linear interpolation between order statistics (the usual "type 7" quantile).
double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

void FixErrorStats::Add(const Eigen::Vector3d& fix_enu, const Eigen::Vector3d& antenna_true_enu) {
  const Eigen::Vector2d e = (fix_enu - antenna_true_enu).head<2>();
  if (e.allFinite()) errors_en_m_.push_back(e);
}

FixErrorSummary FixErrorStats::Summarize() const {
  FixErrorSummary s;
  s.fixes = static_cast<int>(errors_en_m_.size());
  if (errors_en_m_.empty()) return s;
  std::vector<double> horizontal, east, north;
  for (const Eigen::Vector2d& e : errors_en_m_) {
    horizontal.push_back(e.norm());
    east.push_back(e.x());
    north.push_back(e.y());
  }
  s.cep_m = Quantile(horizontal, 0.5);
  s.p95_m = Quantile(horizontal, 0.95);
  s.max_m = *std::max_element(horizontal.begin(), horizontal.end());
  s.offset_en_m = Eigen::Vector2d(Quantile(east, 0.5), Quantile(north, 0.5));
  return s;
}

}  // namespace galio
