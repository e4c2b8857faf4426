// Turns the corner points of a route, as written in a scene file, into a path a car can follow:
// each corner is replaced by a circular arc tangent to both of its straights, and the result is
// resampled at a fixed arc-length spacing, so the path follower sees a smooth, evenly spaced
// polyline whose curvature never exceeds 1 / min_corner_radius_m.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace galio {

struct RouteShape {
  double corner_radius_m = 8.0;      // arc radius at corners, reduced where straights are short
  double min_corner_radius_m = 4.0;  // tighter corners are an error (not drivable)
  double spacing_m = 1.0;            // resampling step along the path

  template <class V>
  void VisitParams(V& v) {
    v.Double("corner_radius_m", &corner_radius_m, "m", 1, 100, "arc radius at route corners");
    v.Double("min_corner_radius_m", &min_corner_radius_m, "m", 1, 100,
             "smallest arc radius accepted where straights are short");
    v.Double("spacing_m", &spacing_m, "m", 0.2, 5, "resampling step of the route");
  }
};

// Fillets and resamples `corners`. The first corner is the start and stays the first point;
// for a closed route the path returns to it (the returned polyline does not repeat it), and the
// start must lie on a straight stretch, not at a turn. Throws ConfigError whose message starts
// with `where` (e.g. "scenes/x.yaml: route.waypoints") for repeated points, U-turns or corners
// too close together for min_corner_radius_m.
std::vector<Eigen::Vector2d> ShapeRoute(const std::vector<Eigen::Vector2d>& corners, bool closed,
                                        const RouteShape& shape, const std::string& where);

}  // namespace galio
