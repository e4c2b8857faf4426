// The world MJCF as text: terrain height field, visual-only scenery, lights, the car included
// from vehicle.xml.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "sim/mujoco_world.h"

namespace galio {
namespace {

// Display colours by Material (in enum order); only for pictures (LiDAR reflectivity lives in
// the sensor models).
Eigen::Vector4d MaterialRgba(Material m) {
  static const double kRgb[][3] = {
      {0.25, 0.25, 0.27},  // asphalt
      {0.72, 0.70, 0.66},  // concrete
      {0.55, 0.60, 0.66},  // metal
      {0.55, 0.72, 0.85},  // glass
      {0.22, 0.52, 0.20},  // foliage
      {0.42, 0.30, 0.18},  // bark
      {0.20, 0.42, 0.70},  // water
      {0.85, 0.35, 0.15},  // vehicle
      {0.95, 0.95, 0.92},  // paint
      {0.95, 0.85, 0.10},  // retro-reflector
  };
  static_assert(sizeof(kRgb) / sizeof(kRgb[0]) == static_cast<size_t>(Material::kCount));
  const size_t i = std::min(static_cast<size_t>(m), static_cast<size_t>(Material::kCount) - 1);
  return {kRgb[i][0], kRgb[i][1], kRgb[i][2], 1.0};
}

// A small deterministic brightness variation so neighbouring objects stay distinguishable.
Eigen::Vector4d Vary(Eigen::Vector4d rgba, size_t index) {
  const double f = 0.88 + 0.24 * std::fmod(static_cast<double>(index) * 0.6180339887, 1.0);
  for (int i = 0; i < 3; ++i) rgba[i] = std::min(1.0, rgba[i] * f);
  return rgba;
}

std::string Rgba(const Eigen::Vector4d& c) {
  std::ostringstream s;
  s << c[0] << ' ' << c[1] << ' ' << c[2] << ' ' << c[3];
  return s.str();
}

std::string YawQuat(double yaw) {
  std::ostringstream s;
  s.precision(12);
  s << std::cos(0.5 * yaw) << " 0 0 " << std::sin(0.5 * yaw);
  return s.str();
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Ear-clipping triangulation of a simple polygon; triangles counter-clockwise.
std::vector<std::array<int, 3>> Triangulate(std::vector<Eigen::Vector2d> poly) {
  double area = 0;
  for (size_t i = 0; i < poly.size(); ++i) area += Cross(poly[i], poly[(i + 1) % poly.size()]);
  std::vector<int> idx(poly.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  if (area < 0) std::reverse(idx.begin(), idx.end());
  std::vector<std::array<int, 3>> tris;
  while (idx.size() > 3) {
    bool clipped = false;
    for (size_t i = 0; i < idx.size() && !clipped; ++i) {
      const int a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i],
                c = idx[(i + 1) % idx.size()];
      if (Cross(poly[b] - poly[a], poly[c] - poly[b]) <= 0) continue;  // reflex vertex
      bool inside = false;
      for (int j : idx) {
        if (j == a || j == b || j == c) continue;
        const Eigen::Vector2d& p = poly[j];
        if (Cross(poly[b] - poly[a], p - poly[a]) >= 0 &&
            Cross(poly[c] - poly[b], p - poly[b]) >= 0 &&
            Cross(poly[a] - poly[c], p - poly[c]) >= 0) {
          inside = true;
          break;
        }
      }
      if (inside) continue;
      tris.push_back({a, b, c});
      idx.erase(idx.begin() + static_cast<long>(i));
      clipped = true;
    }
    if (!clipped) break;  // degenerate polygon: keep what was found
  }
  if (idx.size() == 3) tris.push_back({idx[0], idx[1], idx[2]});
  return tris;
}

// A water polygon as a closed 5 cm thick prism (MuJoCo computes a volume for every mesh).
void WaterMesh(const WaterRegion& water, double z_top, std::ostringstream& asset, size_t index) {
  const auto tris = Triangulate(water.polygon);
  const int n = static_cast<int>(water.polygon.size());
  if (tris.empty()) return;
  asset << "    <mesh name=\"water" << index << "\" vertex=\"";
  for (int layer = 0; layer < 2; ++layer) {
    for (const Eigen::Vector2d& p : water.polygon) {
      asset << p.x() << ' ' << p.y() << ' ' << (layer ? z_top : z_top - 0.05) << ' ';
    }
  }
  asset << "\" face=\"";
  for (const auto& t : tris) {
    asset << t[0] + n << ' ' << t[1] + n << ' ' << t[2] + n << ' ';  // top, facing up
    asset << t[0] << ' ' << t[2] << ' ' << t[1] << ' ';              // bottom, facing down
  }
  // Side walls, oriented by the polygon's winding.
  double area = 0;
  for (int i = 0; i < n; ++i) area += Cross(water.polygon[i], water.polygon[(i + 1) % n]);
  for (int i = 0; i < n; ++i) {
    int a = i, b = (i + 1) % n;
    if (area < 0) std::swap(a, b);
    asset << a << ' ' << b << ' ' << b + n << ' ' << a << ' ' << b + n << ' ' << a + n << ' ';
  }
  asset << "\"/>\n";
}

}  // namespace

std::string WorldXml(const Scene& scene, const HfieldGrid& grid,
                     const MujocoWorldOptions& options) {
  const Eigen::Vector2d center = 0.5 * (scene.min_xy + scene.max_xy);
  const Eigen::Vector2d half = 0.5 * (scene.max_xy - scene.min_xy);
  const double extent = 2.0 * half.norm();
  // MuJoCo needs a positive elevation range even for flat ground.
  const double elevation = std::max(grid.z_max - grid.z_min, 1e-3);
  std::ostringstream x, asset, body;
  x.precision(9);
  asset.precision(9);
  body.precision(9);

  // A plain backdrop below the ground for pictures whose view reaches past the extent.
  std::ostringstream backdrop;
  double backdrop_z = grid.z_min;
  for (const WaterRegion& w : scene.water) backdrop_z = std::min(backdrop_z, w.level_m);
  backdrop_z -= 0.5;
  if (options.scenery) {
    backdrop << "    <geom name=\"backdrop\" type=\"plane\" size=\"" << 2 * extent << ' '
             << 2 * extent << " 1\" pos=\"" << center.x() << ' ' << center.y() << ' ' << backdrop_z
             << "\" rgba=\"0.36 0.38 0.34 1\" contype=\"0\" conaffinity=\"0\"/>\n";
  }

  // Static scenery: visual only (contype = conaffinity = 0).
  const char* kStatic = " contype=\"0\" conaffinity=\"0\" group=\"0\"";
  if (options.scenery) {
    for (size_t i = 0; i < scene.boxes.size(); ++i) {
      const Box& b = scene.boxes[i];
      body << "    <geom type=\"box\" pos=\"" << b.center.x() << ' ' << b.center.y() << ' '
           << b.center.z() << "\" size=\"" << 0.5 * b.size.x() << ' ' << 0.5 * b.size.y() << ' '
           << 0.5 * b.size.z() << "\" quat=\"" << YawQuat(b.yaw_rad) << "\" rgba=\""
           << Rgba(Vary(MaterialRgba(b.material), i)) << '"' << kStatic << "/>\n";
    }
    for (size_t i = 0; i < scene.cylinders.size(); ++i) {
      const Cylinder& c = scene.cylinders[i];
      body << "    <geom type=\"cylinder\" pos=\"" << c.base.x() << ' ' << c.base.y() << ' '
           << c.base.z() + 0.5 * c.height_m << "\" size=\"" << c.radius_m << ' ' << 0.5 * c.height_m
           << "\" rgba=\"" << Rgba(Vary(MaterialRgba(c.material), i)) << '"' << kStatic << "/>\n";
    }
    for (size_t i = 0; i < scene.trees.size(); ++i) {
      const Tree& t = scene.trees[i];
      body << "    <geom type=\"cylinder\" pos=\"" << t.base.x() << ' ' << t.base.y() << ' '
           << t.base.z() + 0.5 * t.trunk_height_m << "\" size=\"" << t.trunk_radius_m << ' '
           << 0.5 * t.trunk_height_m << "\" rgba=\"" << Rgba(MaterialRgba(Material::kBark)) << '"'
           << kStatic << "/>\n";
      body << "    <geom type=\"ellipsoid\" pos=\"" << t.base.x() << ' ' << t.base.y() << ' '
           << t.base.z() + t.canopy_center_z_m << "\" size=\"" << t.canopy_radii.x() << ' '
           << t.canopy_radii.y() << ' ' << t.canopy_radii.z() << "\" rgba=\""
           << Rgba(Vary(MaterialRgba(Material::kFoliage), i)) << '"' << kStatic << "/>\n";
    }
    for (size_t i = 0; i < scene.water.size(); ++i) {
      const WaterRegion& w = scene.water[i];
      if (w.polygon.size() < 3) continue;
      // Drawn at its level, or just above the highest ground under it (within the extent,
      // where there is ground) so that a top view shows all of it.
      Eigen::Vector2d lo = w.polygon[0], hi = w.polygon[0];
      for (const Eigen::Vector2d& p : w.polygon) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      lo = lo.cwiseMax(scene.min_xy);
      hi = hi.cwiseMin(scene.max_xy);
      const Eigen::Vector2d step = ((hi - lo) / 100.0).cwiseMax(Eigen::Vector2d::Constant(0.5));
      double z_top = w.level_m;
      for (double x = lo.x(); x <= hi.x() + 1e-9; x += step.x()) {
        for (double y = lo.y(); y <= hi.y() + 1e-9; y += step.y()) {
          z_top = std::max(z_top, scene.terrain.Height(x, y) + 0.05);
        }
      }
      WaterMesh(w, z_top, asset, i);
      body << "    <geom type=\"mesh\" mesh=\"water" << i << "\" rgba=\""
           << Rgba(MaterialRgba(Material::kWater)) << '"' << kStatic << "/>\n";
    }
    for (size_t i = 0; i < scene.movers.size(); ++i) {
      const MovingVehicle& v = scene.movers[i];
      body << "    <body name=\"mover" << i
           << "\" mocap=\"true\">\n      <geom type=\"box\" size=\"" << 0.5 * v.size.x() << ' '
           << 0.5 * v.size.y() << ' ' << 0.5 * v.size.z() << "\" pos=\"0 0 " << 0.5 * v.size.z()
           << "\" rgba=\"" << Rgba(MaterialRgba(v.material)) << '"' << kStatic
           << "/>\n    </body>\n";
    }
  }

  std::string model_name = scene.name.empty() ? "scene" : scene.name;
  for (char& ch : model_name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';  // safe inside an XML attribute
  }
  x << "<mujoco model=\"galio_" << model_name << "\">\n"
    << "  <compiler angle=\"radian\"/>\n"
    << "  <option timestep=\"" << options.timestep_s
    << "\" integrator=\"Euler\" cone=\"elliptic\" impratio=\"10\"/>\n"
    << "  <statistic extent=\"" << extent << "\" center=\"" << center.x() << ' ' << center.y()
    << " 0\"/>\n"
    << "  <visual>\n"
    << "    <global offwidth=\"" << options.offscreen_width << "\" offheight=\""
    << options.offscreen_height << "\" fovy=\"45\"/>\n"
    << "    <quality shadowsize=\"4096\" offsamples=\"4\"/>\n"
    << "    <headlight ambient=\"0.3 0.3 0.3\" diffuse=\"0.35 0.35 0.35\" specular=\"0 0 0\"/>\n"
    << "    <map znear=\"0.0005\" zfar=\"20\" shadowclip=\"0.55\"/>\n"
    << "  </visual>\n"
    << "  <asset>\n"
    << "    <hfield name=\"terrain\" nrow=\"" << grid.nrow << "\" ncol=\"" << grid.ncol
    << "\" size=\"" << half.x() << ' ' << half.y() << ' ' << elevation << " 1\"/>\n"
    << "    <texture name=\"ground_grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.52 0.56 0.48\" "
       "rgb2=\"0.50 0.54 0.46\" mark=\"edge\" markrgb=\"0.42 0.45 0.38\" width=\"256\" "
       "height=\"256\"/>\n"
    << "    <material name=\"ground\" texture=\"ground_grid\" texrepeat=\"" << half.x() / 10.0
    << ' ' << half.y() / 10.0 << "\" specular=\"0\" shininess=\"0\"/>\n"
    << "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.55 0.7 0.9\" "
       "rgb2=\"0.95 0.97 1\" width=\"64\" height=\"64\"/>\n"
    << asset.str() << "  </asset>\n"
    << "  <worldbody>\n"
    << "    <light name=\"sun\" directional=\"true\" castshadow=\"true\" pos=\"" << center.x()
    << ' ' << center.y() << ' ' << 2 * extent << "\" dir=\"0.35 0.25 -1\" diffuse=\"0.55 0.55 "
    << "0.52\" specular=\"0.1 0.1 0.1\"/>\n"
    << "    <geom name=\"ground\" type=\"hfield\" hfield=\"terrain\" material=\"ground\" pos=\""
    << center.x() << ' ' << center.y() << ' ' << grid.z_min
    << "\" contype=\"0\" conaffinity=\"1\" condim=\"3\" group=\"0\"/>\n"
    << backdrop.str() << body.str() << "  </worldbody>\n"
    << "  <include file=\"" << kVehicleXmlFile << "\"/>\n"
    << "</mujoco>\n";
  return x.str();
}

}  // namespace galio
