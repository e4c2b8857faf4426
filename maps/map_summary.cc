#include "maps/map_summary.h"

#include <cstdio>
#include <map>

namespace galio {
namespace {

std::string Format(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char text[256];
  std::snprintf(text, sizeof(text), format, a, b, c, d);
  return text;
}

std::string Sigma(const Eigen::Vector3d& s) {
  if (s.head<2>().minCoeff() < 0) return "not estimated";
  if (s.z() < 0) {
    return Format("%.2f / %.2f m (east / north, 1 sigma; the height is the first session's)", s.x(),
                  s.y(), 0, 0);
  }
  return Format("%.2f / %.2f / %.2f m (east / north / up, 1 sigma)", s.x(), s.y(), s.z());
}

}  // namespace

std::string MapSummaryText(const SessionMap& map) {
  std::string out;
  const Georeference& g = map.georeference;
  out += "georeference: ";
  out += g.georeferenced ? "ENU at " : "not georeferenced (the first session's odometry frame); ";
  out +=
      Format("origin %.8f, %.8f, %.2f m (WGS84)\n", g.latitude_deg, g.longitude_deg, g.altitude_m);
  out += "  uncertainty: " + Sigma(g.sigma_enu_m);
  int estimated = 0;
  for (const MapSession& s : map.sessions) estimated += s.gps_offset_sigma_m.x() >= 0;
  if (g.sigma_enu_m.x() >= 0) {
    out += Format(", from %.0f sessions' fixes (each receiver's common offset averaged down)",
                  estimated, 0, 0, 0);
  }
  out += "\n";
  // Per session: keyframes, their path and time span, fixes used of given.
  std::map<int, int> keyframes, fixes, used;
  std::map<int, double> path_m, first_t, last_t;
  std::map<int, Eigen::Vector3d> last_position;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const MapKeyframe& k : map.keyframes) {
    const Eigen::Vector3d p = k.T_map_imu.translation();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    if (keyframes[k.session]++ == 0) {
      first_t[k.session] = k.t;
    } else {
      path_m[k.session] += (p - last_position[k.session]).norm();
    }
    last_t[k.session] = k.t;
    last_position[k.session] = p;
  }
  for (const MapFix& f : map.fixes) {
    ++fixes[f.session];
    used[f.session] += f.used;
  }
  out += "sessions: " + std::to_string(map.sessions.size()) + "\n";
  for (const MapSession& s : map.sessions) {
    const std::string own =
        keyframes[s.id] == 0
            ? std::string("no keyframes of its own (the map had its places)")
            : std::to_string(keyframes[s.id]) + " keyframes over " +
                  Format("%.0f m and %.0f s", path_m[s.id], last_t[s.id] - first_t[s.id]);
    out += "  " + std::to_string(s.id) + ": " + s.start_time_utc + ", " + own + ", " +
           std::to_string(used[s.id]) + " of " + std::to_string(fixes[s.id]) +
           " fixes used; GPS offset " +
           (s.gps_offset_sigma_m.x() < 0
                ? std::string("not estimated")
                : Format("%.2f, %.2f m (sigma %.2f m)", s.gps_offset_enu_m.x(),
                         s.gps_offset_enu_m.y(), s.gps_offset_sigma_m.x(), 0)) +
           "\n     from " + s.dataset + " (galio " + s.galio_version + ")\n";
  }
  out += "keyframes: " + std::to_string(map.keyframes.size());
  if (!map.keyframes.empty()) {
    out +=
        Format(", extent %.1f x %.1f x %.1f m", hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z());
    out += Format(" (east %.1f..%.1f, north %.1f..%.1f)", lo.x(), hi.x(), lo.y(), hi.y());
  }
  out += "\n";
  std::map<MapEdge::Kind, int> edges;
  for (const MapEdge& e : map.edges) ++edges[e.kind];
  out += "pose graph: " + std::to_string(map.edges.size()) + " edges (" +
         std::to_string(edges[MapEdge::Kind::kOdometry]) + " odometry, " +
         std::to_string(edges[MapEdge::Kind::kLoop]) + " loop, " +
         std::to_string(edges[MapEdge::Kind::kInterSession]) + " between sessions)\n";
  out += "dense map: " + std::to_string(map.dense.points.size()) + " points\n";
  return out;
}

}  // namespace galio
