// A saved map: a folder with
//   map.pcd      binary PCD, fields x y z intensity (float32), the map's points in the world
//                frame (local ENU at the origin, metres); VIEWPOINT is identity, so PCL,
//                CloudCompare and the ROS tools show the points as they are stored;
//   origin.yaml  the ENU origin: latitude, longitude [deg, WGS84], altitude [m, ellipsoidal],
//                frame: ENU.
// Every file is written atomically (atomic_file.h). Readers throw std::runtime_error naming the
// file and the problem for a missing or malformed file.
#pragma once

#include <string>

#include "common/map_cloud.h"

namespace galio {

struct MapOrigin {
  double latitude_deg = 0;   // [deg] WGS84
  double longitude_deg = 0;  // [deg] WGS84
  double altitude_m = 0;     // [m] ellipsoidal height
};

struct SavedMap {
  MapCloud cloud;
  MapOrigin origin;
};

inline constexpr const char* kMapPcdFile = "map.pcd";
inline constexpr const char* kMapOriginFile = "origin.yaml";

void WriteMapPcd(const std::string& path, const MapCloud& map);
// The same points as a binary little-endian PLY (x y z intensity, float32): MeshLab,
// CloudCompare, Open3D and Blender read it.
void WriteMapPly(const std::string& path, const MapCloud& map);
// Reads any binary PCD with fields x y z (intensity 0 when absent); non-finite points are an
// error.
MapCloud ReadMapPcd(const std::string& path);

// Throws std::invalid_argument for a latitude outside [-90, 90], a longitude outside
// [-180, 180] or a value that is not finite.
void WriteOriginYaml(const std::string& path, double latitude_deg, double longitude_deg,
                     double altitude_m);
MapOrigin ReadOriginYaml(const std::string& path);

// dir/map.pcd and dir/origin.yaml; WriteMap creates dir when missing.
void WriteMap(const std::string& dir, const MapCloud& map, const MapOrigin& origin);
SavedMap ReadMap(const std::string& dir);

}  // namespace galio
