#include "closed_loop/map_steering.h"

#include <cstdio>

#include "closed_loop/localization_output.h"

namespace galio {

MapSteering::Pose MapSteering::Update(const Eigen::Isometry3d& T_odom_imu,
                                      const std::optional<Eigen::Isometry3d>& T_map_imu,
                                      const Eigen::Isometry3d& T_odom_anchor) {
  Pose p{T_odom_imu, T_odom_anchor};
  if (T_map_imu) {
    if (!anchor_in_map_) {
      anchor_in_map_ = *T_map_imu * T_odom_imu.inverse() * T_odom_anchor;
      if (taught_) {
        if (const std::optional<Eigen::Isometry3d> T = taught_->Fit(*anchor_in_map_)) {
          anchor_in_map_ = *T;
        }
      }
    }
    p = {Repeated(*T_map_imu), *anchor_in_map_};
    last_in_map_ = T_map_imu;
    last_odometry_ = T_odom_imu;
  } else if (anchor_in_map_) {
    p = {Repeated(*last_in_map_ * last_odometry_.inverse() * T_odom_imu), *anchor_in_map_};
  }
  return p;
}

TaughtRoute TaughtRouteOnMap(const ReferencePath& path, double path_length_m,
                             const Eigen::Isometry3d& T_world_route,
                             const Eigen::Vector3d& rear_axle_body, const SessionMap& map) {
  const Eigen::Isometry3d T_route_world = Levelled(T_world_route).inverse();
  std::vector<Eigen::Vector2d> route;
  for (double d = 0; d <= path_length_m; d += 1.0) {
    const Eigen::Vector2d p = path.At(d).p;
    route.push_back((T_route_world * Eigen::Vector3d(p.x(), p.y(), 0)).head<2>());
  }
  const TaughtRouteConfig config;
  std::vector<Eigen::Vector2d> taught;
  std::vector<bool> fixed;
  for (const MapKeyframe& k : map.keyframes) {
    taught.push_back((map.georeference.T_enu_map * k.T_map_imu * rear_axle_body).head<2>());
    const FeatureCloud& f = k.features_imu;
    fixed.push_back(f.edges.size() + f.surfaces.size() + f.poles.size() >=
                    static_cast<size_t>(config.min_structure_points));
  }
  return TaughtRoute(std::move(route), std::move(taught), std::move(fixed), config);
}

std::string MapSteering::TaughtSummary() const {
  char line[200];
  std::snprintf(line, sizeof line,
                taught() ? "the route laid onto the map's keyframe path (%.2f m RMS, %.2f m from "
                           "the start found in the map)"
                         : "the route not laid onto the map's keyframe path (%.2f m RMS, %.2f m "
                           "from the start found in the map): steering on that start",
                taught_ ? taught_->rms_m() : 0.0, taught_ ? taught_->rms_found_m() : 0.0);
  return line;
}

Eigen::Isometry3d MapSteering::Repeated(const Eigen::Isometry3d& T_out) const {
  if (!taught() || !anchor_in_map_) return T_out;
  const Eigen::Isometry3d A = Levelled(*anchor_in_map_);
  return A * taught_->Repeat(A.inverse() * T_out);
}

}  // namespace galio
