// Meshes of a scene's static opaque surfaces, as the ray caster hands them to Embree: the
// terrain as a regular grid of quads sampling Terrain::Height, and the objects (boxes,
// cylinders, tree trunks) as one triangle list with a material per triangle.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/scene.h"

namespace galio {

// The ground grid over [min_xy, max_xy] with spacing terrain.cell_m; the last row and column
// are moved onto max_xy so the mesh covers the extent exactly. Throws ConfigError for a bad
// cell size or extent.
class TerrainGrid {
 public:
  explicit TerrainGrid(const Scene& scene);

  int VerticesX() const { return nx_; }
  int VerticesY() const { return ny_; }
  size_t VertexCount() const { return static_cast<size_t>(nx_) * ny_; }
  size_t QuadCount() const { return static_cast<size_t>(nx_ - 1) * (ny_ - 1); }

  // Fills VertexCount() float triples x, y, z [m], row by row along x.
  void WriteVertices(float* xyz) const;
  // Fills QuadCount() index quadruples, counter-clockwise seen from above (normal up).
  void WriteQuads(uint32_t* indices) const;

 private:
  double X(int i) const;
  double Y(int j) const;

  const Terrain& terrain_;
  Eigen::Vector2d min_xy_, max_xy_;
  double cell_m_;
  int nx_, ny_;
};

// A list of triangles with one material each; winding is outward but callers must not rely on
// it (the ray caster flips normals to face the ray).
struct TriangleList {
  std::vector<float> vertices;      // x, y, z per vertex [m]
  std::vector<uint32_t> indices;    // 3 per triangle
  std::vector<Material> materials;  // 1 per triangle

  size_t VertexCount() const { return vertices.size() / 3; }
  size_t TriangleCount() const { return materials.size(); }

  // An oriented box (yaw about z): 8 vertices, 12 triangles.
  void AddBox(const Box& box);
  // A vertical prism with `sides` faces and both caps standing in for a cylinder. Its
  // circumradius is chosen so the polygon has the circle's area: the range error to its
  // side is then within about +-1 % of the radius for 16 sides, instead of 0..-2 %.
  void AddPrism(const Eigen::Vector3d& base, double radius_m, double height_m, int sides,
                Material material);

 private:
  uint32_t AddVertex(const Eigen::Vector3d& p);
  void AddTriangle(uint32_t a, uint32_t b, uint32_t c, Material material);
};

// Boxes, cylinders and tree trunks (bark, up to the canopy centre) of a scene.
TriangleList StaticObjectTriangles(const Scene& scene, int cylinder_sides);

}  // namespace galio
