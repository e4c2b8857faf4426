#include "drivers/files/map_io.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "drivers/files/atomic_file.h"
#include "drivers/files/pcd_io.h"

namespace galio {
namespace {

static_assert(sizeof(MapPoint) == 16, "MapPoint must be four packed floats (the PCD record)");

[[noreturn]] void Fail(const std::string& what, const std::string& path,
                       const std::string& problem) {
  throw std::runtime_error(what + " '" + path + "': " + problem);
}

std::string Join(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

bool ValidOrigin(double latitude_deg, double longitude_deg, double altitude_m) {
  return std::isfinite(latitude_deg) && std::isfinite(longitude_deg) && std::isfinite(altitude_m) &&
         std::abs(latitude_deg) <= 90.0 && std::abs(longitude_deg) <= 180.0;
}

}  // namespace

void WriteMapPcd(const std::string& path, const MapCloud& map) {
  const size_t n = map.points.size();
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "# .PCD v0.7 - Point Cloud Data file format\n"
        << "VERSION 0.7\n"
        << "FIELDS x y z intensity\n"
        << "SIZE 4 4 4 4\n"
        << "TYPE F F F F\n"
        << "COUNT 1 1 1 1\n"
        << "WIDTH " << n << "\n"
        << "HEIGHT 1\n"
        << "VIEWPOINT 0 0 0 1 0 0 0\n"
        << "POINTS " << n << "\n"
        << "DATA binary\n";
    out.write(reinterpret_cast<const char*>(map.points.data()),
              static_cast<std::streamsize>(n * sizeof(MapPoint)));
  });
}

void WriteMapPly(const std::string& path, const MapCloud& map) {
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the PLY is written little-endian");
  const size_t n = map.points.size();
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "ply\n"
        << "format binary_little_endian 1.0\n"
        << "comment galio map: local ENU at the map's origin [m]\n"
        << "element vertex " << n << "\n"
        << "property float x\n"
        << "property float y\n"
        << "property float z\n"
        << "property float intensity\n"
        << "end_header\n";
    out.write(reinterpret_cast<const char*>(map.points.data()),
              static_cast<std::streamsize>(n * sizeof(MapPoint)));
  });
}

MapCloud ReadMapPcd(const std::string& path) {
  const LidarScan scan = ReadPcd(path);  // throws naming the file
  MapCloud map;
  map.points.reserve(scan.points.size());
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
        !std::isfinite(p.intensity)) {
      Fail("map file", path, "point " + std::to_string(i) + " is not finite");
    }
    map.points.push_back({p.x, p.y, p.z, p.intensity});
  }
  return map;
}

void WriteOriginYaml(const std::string& path, double latitude_deg, double longitude_deg,
                     double altitude_m) {
  if (!ValidOrigin(latitude_deg, longitude_deg, altitude_m)) {
    throw std::invalid_argument("map origin for '" + path + "' out of range: latitude " +
                                std::to_string(latitude_deg) + ", longitude " +
                                std::to_string(longitude_deg) + ", altitude " +
                                std::to_string(altitude_m));
  }
  // 1e-10 deg is 0.01 mm on the ground: the text keeps the origin exact for any use.
  char text[512];
  std::snprintf(text, sizeof(text),
                "# Origin of the map's local ENU frame (x east, y north, z up).\n"
                "latitude: %.10f  # [deg] WGS84\n"
                "longitude: %.10f  # [deg] WGS84\n"
                "altitude: %.4f  # [m] ellipsoidal height\n"
                "frame: ENU\n",
                latitude_deg, longitude_deg, altitude_m);
  WriteFileAtomically(path, [&](std::ostream& out) { out << text; });
}

MapOrigin ReadOriginYaml(const std::string& path) {
  const char* what = "map origin file";
  YAML::Node node;
  try {
    node = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    Fail(what, path, "cannot open");
  } catch (const YAML::Exception& e) {
    Fail(what, path, std::string("not valid YAML: ") + e.what());
  }
  if (!node.IsMap()) Fail(what, path, "expected keys latitude, longitude, altitude, frame");
  auto number = [&](const char* key) {
    const YAML::Node v = node[key];
    if (!v) Fail(what, path, std::string("no '") + key + "'");
    try {
      return v.as<double>();
    } catch (const YAML::Exception&) {
      Fail(what, path, std::string("'") + key + "' is not a number");
    }
  };
  MapOrigin o;
  o.latitude_deg = number("latitude");
  o.longitude_deg = number("longitude");
  o.altitude_m = number("altitude");
  if (!ValidOrigin(o.latitude_deg, o.longitude_deg, o.altitude_m)) {
    Fail(what, path, "latitude, longitude or altitude out of range");
  }
  const YAML::Node frame = node["frame"];
  if (!frame || !frame.IsScalar() || frame.Scalar() != "ENU") {
    Fail(what, path, "'frame' must be ENU");
  }
  return o;
}

void WriteMap(const std::string& dir, const MapCloud& map, const MapOrigin& origin) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) Fail("map folder", dir, "cannot create: " + ec.message());
  WriteOriginYaml(Join(dir, kMapOriginFile), origin.latitude_deg, origin.longitude_deg,
                  origin.altitude_m);
  WriteMapPcd(Join(dir, kMapPcdFile), map);
}

SavedMap ReadMap(const std::string& dir) {
  SavedMap saved;
  saved.origin = ReadOriginYaml(Join(dir, kMapOriginFile));
  saved.cloud = ReadMapPcd(Join(dir, kMapPcdFile));
  return saved;
}

}  // namespace galio
