// The map the map builder assembles: points in the world frame (local ENU) with intensity,
// the content of a saved map.pcd (drivers/files/map_io.h).
#pragma once

#include <Eigen/Geometry>
#include <vector>

namespace galio {

struct MapPoint {
  float x = 0, y = 0, z = 0;  // [m] world frame
  float intensity = 0;        // mean reflectivity of the points merged here, 0..255 (VLP-16)
};

struct MapCloud {
  std::vector<MapPoint> points;
};

// Every point moved by T (into another frame: a map's ENU, another map's frame).
inline void TransformCloud(const Eigen::Isometry3d& T, MapCloud* cloud) {
  for (MapPoint& p : cloud->points) {
    const Eigen::Vector3d q = T * Eigen::Vector3d(p.x, p.y, p.z);
    p.x = static_cast<float>(q.x());
    p.y = static_cast<float>(q.y());
    p.z = static_cast<float>(q.z());
  }
}

}  // namespace galio
