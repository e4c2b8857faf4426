#include "apps/status_table.h"

#include <algorithm>
#include <cstdio>
#include <variant>

namespace galio {
namespace {

using StatusValue = std::variant<int, double, const char*>;

struct StatusColumn {
  const char* name;
  const char* format;  // printf conversion of its value
  StatusValue (*value)(const StatusRow&);
};

// status.csv: one row per revolution, these columns in this order. The header and every row
// are written from this table alone, so they cannot drift apart.
using Row = StatusRow;
using V = StatusValue;
const StatusColumn kStatusColumns[] = {
    // [s] the revolution's last firing, and EstimatorStatusName.
    {"t", "%.6f", [](const Row& r) -> V { return r.e.t; }},
    {"status", "%s", [](const Row& r) -> V { return EstimatorStatusName(r.e.status); }},
    // Features registered, and their matches.
    {"edges", "%d", [](const Row& r) -> V { return r.e.edges; }},
    {"surfaces", "%d", [](const Row& r) -> V { return r.e.surfaces; }},
    {"ground", "%d", [](const Row& r) -> V { return r.e.ground; }},
    {"correspondences", "%d", [](const Row& r) -> V { return r.e.correspondences; }},
    // [ms] time by stage.
    {"frontend_ms", "%.3f", [](const Row& r) -> V { return r.e.frontend_ms; }},
    {"registration_ms", "%.3f", [](const Row& r) -> V { return r.e.registration_ms; }},
    {"window_ms", "%.3f", [](const Row& r) -> V { return r.e.window_ms; }},
    {"gps_ms", "%.3f", [](const Row& r) -> V { return r.gps_ms; }},
    {"map_ms", "%.3f", [](const Row& r) -> V { return r.map_ms; }},
    // 1 once the GPS pose graph is aligned to ENU.
    {"gps_aligned", "%d", [](const Row& r) -> V { return r.gps_aligned ? 1 : 0; }},
    // [rad/s] the gyro bias, [m/s^2] the accelerometer bias.
    {"bgx", "%.6f", [](const Row& r) -> V { return r.e.state.gyro_bias.x(); }},
    {"bgy", "%.6f", [](const Row& r) -> V { return r.e.state.gyro_bias.y(); }},
    {"bgz", "%.6f", [](const Row& r) -> V { return r.e.state.gyro_bias.z(); }},
    {"bax", "%.5f", [](const Row& r) -> V { return r.e.state.accel_bias.x(); }},
    {"bay", "%.5f", [](const Row& r) -> V { return r.e.state.accel_bias.y(); }},
    {"baz", "%.5f", [](const Row& r) -> V { return r.e.state.accel_bias.z(); }},
    // [deg] the frame was re-levelled by this much at the revolution.
    {"relevel_deg", "%.3f", [](const Row& r) -> V { return r.e.relevelled_deg; }},
    // [ms] loop closure's time, and its outcome (LoopOutcomeName, "off").
    {"loop_ms", "%.3f", [](const Row& r) -> V { return r.loop_ms; }},
    {"loop", "%s", [](const Row& r) -> V { return r.loop; }},
    // [m] the registration minus the IMU prediction, predicted IMU frame (what the gate judged).
    {"offset_x", "%.4f", [](const Row& r) -> V { return r.e.registration_offset_body.x(); }},
    {"offset_y", "%.4f", [](const Row& r) -> V { return r.e.registration_offset_body.y(); }},
    {"offset_z", "%.4f", [](const Row& r) -> V { return r.e.registration_offset_body.z(); }},
    // [m] the registration's weakest position sigma (inf: some direction not fixed at all).
    {"weakest_sigma_m", "%.4g", [](const Row& r) -> V { return r.e.weakest_sigma_m; }},
    // Features dropped as on moving objects.
    {"moving", "%d", [](const Row& r) -> V { return r.e.moving; }},
    // "ok", or the solves at this revolution whose answer was unusable, joined by '+': window
    // (the sliding window; the state is the IMU prediction), gps (the pose graph; its poses
    // stayed), smoother (an outage; the window's estimate stayed).
    {"solve", "%s", [](const Row& r) -> V { return r.solve.c_str(); }},
    // Narrow standing objects' returns registered (narrow_objects.h); last, so the columns
    // before keep their places.
    {"poles", "%d", [](const Row& r) -> V { return r.e.poles; }},
};

std::string FormatValue(const char* format, const StatusValue& value) {
  return std::visit(
      [format](auto v) {
        const int n = std::snprintf(nullptr, 0, format, v);
        std::string text(static_cast<size_t>(std::max(n, 0)) + 1, '\0');
        std::snprintf(text.data(), text.size(), format, v);
        text.resize(text.size() - 1);
        return text;
      },
      value);
}

}  // namespace

std::string StatusHeader() {
  std::string line;
  for (const StatusColumn& c : kStatusColumns) {
    if (&c != kStatusColumns) line += ',';
    line += c.name;
  }
  return line + "\n";
}

std::string StatusLine(const StatusRow& row) {
  std::string line;
  for (const StatusColumn& c : kStatusColumns) {
    if (&c != kStatusColumns) line += ',';
    line += FormatValue(c.format, c.value(row));
  }
  return line + "\n";
}

}  // namespace galio
