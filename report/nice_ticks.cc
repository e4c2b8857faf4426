#include "report/nice_ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace galio {

double NiceStep(double x) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(x)));
  for (double f : {1.0, 2.0, 5.0}) {
    // A relative tolerance, so that 0.2 (not exactly representable) maps to 0.2, not 0.5.
    if (f * magnitude >= x * (1 - 1e-9)) return f * magnitude;
  }
  return 10.0 * magnitude;
}

TickAxis NiceAxis(double data_lo, double data_hi, int target_ticks) {
  if (!std::isfinite(data_lo) || !std::isfinite(data_hi)) {
    throw std::invalid_argument("axis limits must be finite");
  }
  if (target_ticks < 1) throw std::invalid_argument("an axis needs at least one tick interval");
  if (data_lo > data_hi) std::swap(data_lo, data_hi);
  if (data_hi - data_lo <= 1e-12 * std::max(1.0, std::abs(data_hi))) {
    const double pad = data_lo == 0 ? 1.0 : 0.1 * std::abs(data_lo);
    data_lo -= pad;
    data_hi += pad;
  }
  TickAxis axis;
  axis.step = NiceStep((data_hi - data_lo) / target_ticks);
  // Limits on whole steps; the tolerance keeps a limit that is a tick (up to rounding) in place.
  const double eps = 1e-9;
  const long first = static_cast<long>(std::floor(data_lo / axis.step + eps));
  const long last = static_cast<long>(std::ceil(data_hi / axis.step - eps));
  axis.lo = first * axis.step;
  axis.hi = last * axis.step;
  for (long i = first; i <= last; ++i) axis.ticks.push_back(i * axis.step);
  return axis;
}

TickAxis LogAxis(double data_lo, double data_hi) {
  if (!(data_lo > 0) || !(data_hi > 0) || !std::isfinite(data_lo) || !std::isfinite(data_hi)) {
    throw std::invalid_argument("a logarithmic axis needs finite positive limits");
  }
  if (data_lo > data_hi) std::swap(data_lo, data_hi);
  const double eps = 1e-9;
  const int first = static_cast<int>(std::floor(std::log10(data_lo) + eps));
  int last = static_cast<int>(std::ceil(std::log10(data_hi) - eps));
  if (last == first) ++last;
  TickAxis axis;
  axis.log = true;
  axis.lo = std::pow(10.0, first);
  axis.hi = std::pow(10.0, last);
  axis.step = 0;
  for (int k = first; k <= last; ++k) {
    const double decade = std::pow(10.0, k);
    axis.ticks.push_back(decade);
    if (last - first <= 2 && k < last) {
      axis.ticks.push_back(2 * decade);
      axis.ticks.push_back(5 * decade);
    }
  }
  return axis;
}

std::string TickLabel(const TickAxis& axis, double value) {
  if (!axis.log) return FormatTick(value, axis.step);
  return FormatTick(value, std::pow(10.0, std::floor(std::log10(value) + 1e-9)));
}

std::string FormatTick(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  if (std::abs(value) < 0.5 * step) value = 0.0;  // the tick at zero, whatever rounding left
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

}  // namespace galio
