// Axis ticks at "nice" values (1, 2 or 5 times a power of ten), as people label plots.
#pragma once

#include <string>
#include <vector>

namespace galio {

struct TickAxis {
  double lo = 0, hi = 1;      // axis limits: the data range widened to whole steps (decades)
  double step = 0.2;          // distance between ticks (linear axes)
  std::vector<double> ticks;  // lo, lo + step, ..., hi; or 10^k (and 2, 5 x 10^k) when log
  bool log = false;           // logarithmic: positions go with log10(value)
};

// Ticks covering [data_lo, data_hi] with about target_ticks intervals (at most about 1.5x as
// many). An empty or zero-width range is widened around its value first. Throws
// std::invalid_argument for non-finite limits or target_ticks < 1.
TickAxis NiceAxis(double data_lo, double data_hi, int target_ticks = 6);

// A logarithmic axis over [data_lo, data_hi] (both > 0, std::invalid_argument otherwise),
// widened to whole decades; ticks at every decade, and at 2 and 5 times them when the axis
// spans at most two decades.
TickAxis LogAxis(double data_lo, double data_hi);

// The label of a tick of `axis` (FormatTick with the step, or the tick's own decade).
std::string TickLabel(const TickAxis& axis, double value);

// The smallest of 1, 2, 5, 10 times a power of ten that is >= x (x > 0).
double NiceStep(double x);

// A tick label with just enough decimals for the step: FormatTick(0.25, 0.05) == "0.25",
// FormatTick(100, 50) == "100"; never "-0".
std::string FormatTick(double value, double step);

}  // namespace galio
