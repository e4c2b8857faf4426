// Embree scene construction and the Cast / Occluded queries.
#include "sim/ray_caster.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "estimator/common/params.h"
#include "sim/ray_shapes.h"
#include "sim/scene_mesh.h"

namespace galio {
namespace {

// Fixed geometry ids, so a hit's geomID tells what was hit without a lookup.
constexpr unsigned kTerrainGeom = 0;
constexpr unsigned kObjectGeom = 1;
constexpr unsigned kCanopyGeom = 2;
constexpr unsigned kWaterGeom = 3;

struct GeometryDeleter {
  void operator()(RTCGeometryTy* g) const { rtcReleaseGeometry(g); }
};
using Geometry = std::unique_ptr<RTCGeometryTy, GeometryDeleter>;

const char* ErrorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "unrecognised error";
}

RTCBuildQuality ParseQuality(const std::string& name) {
  if (name == "low") return RTC_BUILD_QUALITY_LOW;
  if (name == "medium") return RTC_BUILD_QUALITY_MEDIUM;
  if (name == "high") return RTC_BUILD_QUALITY_HIGH;
  throw ConfigError("ray caster build_quality must be low, medium or high, got '" + name + "'");
}

Eigen::Vector3f UnitFacing(Eigen::Vector3f n, const Eigen::Vector3f& direction) {
  const float norm = n.norm();
  n = norm > 0.0f ? Eigen::Vector3f(n / norm) : Eigen::Vector3f(-direction.normalized());
  return n.dot(direction) > 0.0f ? Eigen::Vector3f(-n) : n;
}

}  // namespace

void RayCaster::OnEmbreeError(void* user, RTCError code, const char* message) {
  auto* log = static_cast<ErrorLog*>(user);
  const std::lock_guard<std::mutex> lock(log->mutex);
  log->text = std::string(ErrorName(code)) + ": " + (message ? message : "");
}

RayCaster::RayCaster(const Scene& scene, const RayCasterConfig& config)
    : cylinder_sides_(config.cylinder_sides), terrain_(scene.terrain), movers_(scene.movers) {
  if (config.ray_mode == "packet16") {
    mode_ = Mode::kPacket16;
  } else if (config.ray_mode == "single") {
    mode_ = Mode::kSingle;
  } else if (config.ray_mode == "stream") {
    mode_ = Mode::kStream;
  } else {
    throw ConfigError("ray caster ray_mode must be packet16, single or stream, got '" +
                      config.ray_mode + "'");
  }
  const RTCBuildQuality quality = ParseQuality(config.build_quality);
  for (const MovingVehicle& m : movers_) {
    if (!(m.size.minCoeff() > 0.0)) {
      throw ConfigError("mover '" + m.name + "' needs a positive size");
    }
  }

  device_.reset(rtcNewDevice(nullptr));
  if (!device_) {
    throw std::runtime_error(std::string("Embree: cannot create a device: ") +
                             ErrorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(device_.get(), OnEmbreeError, &error_log_);
  scene_.reset(rtcNewScene(device_.get()));
  ThrowOnError("creating the scene");
  rtcSetSceneBuildQuality(scene_.get(), quality);
  rtcSetSceneFlags(scene_.get(), config.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);

  AddTerrain(scene);
  AddObjects(scene);
  AddCanopies(scene);
  AddWater(scene);
  rtcCommitScene(scene_.get());
  ThrowOnError("building the BVH");
}

RayCaster::~RayCaster() = default;

void RayCaster::ThrowOnError(const std::string& step) const {
  const RTCError code = rtcGetDeviceError(device_.get());
  if (code == RTC_ERROR_NONE) return;
  const std::lock_guard<std::mutex> lock(error_log_.mutex);
  throw std::runtime_error(
      "Embree failed while " + step + ": " +
      (error_log_.text.empty() ? std::string(ErrorName(code)) : error_log_.text));
}

void RayCaster::AddTerrain(const Scene& scene) {
  const TerrainGrid grid(scene);
  Geometry geometry(rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_QUAD));
  ThrowOnError("creating the terrain mesh");
  auto* vertices = static_cast<float*>(
      rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                              3 * sizeof(float), grid.VertexCount()));
  auto* quads = static_cast<uint32_t*>(
      rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4,
                              4 * sizeof(uint32_t), grid.QuadCount()));
  ThrowOnError("allocating the terrain mesh");
  grid.WriteVertices(vertices);
  grid.WriteQuads(quads);
  terrain_quads_ = grid.QuadCount();
  rtcSetGeometryMask(geometry.get(), kMaskOpaque);
  rtcCommitGeometry(geometry.get());
  rtcAttachGeometryByID(scene_.get(), geometry.get(), kTerrainGeom);
  ThrowOnError("adding the terrain mesh");
}

void RayCaster::AddObjects(const Scene& scene) {
  if (cylinder_sides_ < 3) {
    throw ConfigError("ray caster cylinder_sides must be >= 3, got " +
                      std::to_string(cylinder_sides_));
  }
  TriangleList list = StaticObjectTriangles(scene, cylinder_sides_);
  if (list.TriangleCount() == 0) return;
  Geometry geometry(rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
  ThrowOnError("creating the object mesh");
  auto* vertices = static_cast<float*>(
      rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                              3 * sizeof(float), list.VertexCount()));
  auto* triangles = static_cast<uint32_t*>(
      rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(uint32_t), list.TriangleCount()));
  ThrowOnError("allocating the object mesh");
  std::copy(list.vertices.begin(), list.vertices.end(), vertices);
  std::copy(list.indices.begin(), list.indices.end(), triangles);
  object_materials_ = std::move(list.materials);
  rtcSetGeometryMask(geometry.get(), kMaskOpaque);
  rtcCommitGeometry(geometry.get());
  rtcAttachGeometryByID(scene_.get(), geometry.get(), kObjectGeom);
  ThrowOnError("adding the object mesh");
}

void RayCaster::AddCanopies(const Scene& scene) {
  for (size_t i = 0; i < scene.trees.size(); ++i) {
    const Tree& tree = scene.trees[i];
    if (!(tree.canopy_radii.minCoeff() > 0.0) || !(tree.mean_free_path_m > 0.0)) {
      throw ConfigError("tree " + std::to_string(i) +
                        ": canopy radii and mean_free_path_m must be positive");
    }
    canopies_.push_back({tree.base + Eigen::Vector3d(0, 0, tree.canopy_center_z_m),
                         tree.canopy_radii, tree.mean_free_path_m});
  }
  if (canopies_.empty()) return;
  Geometry geometry(NewCanopyGeometry(device_.get(), &canopies_));
  ThrowOnError("creating the canopies");
  rtcSetGeometryMask(geometry.get(), kMaskOpaque);
  rtcCommitGeometry(geometry.get());
  rtcAttachGeometryByID(scene_.get(), geometry.get(), kCanopyGeom);
  ThrowOnError("adding the canopies");
}

void RayCaster::AddWater(const Scene& scene) {
  for (size_t i = 0; i < scene.water.size(); ++i) {
    const WaterRegion& region = scene.water[i];
    if (region.polygon.size() < 3) {
      throw ConfigError("water region " + std::to_string(i) + " needs at least 3 vertices");
    }
    WaterShape shape{region.polygon, region.level_m, region.polygon[0], region.polygon[0]};
    for (const Eigen::Vector2d& p : region.polygon) {
      shape.min_xy = shape.min_xy.cwiseMin(p);
      shape.max_xy = shape.max_xy.cwiseMax(p);
    }
    water_.push_back(std::move(shape));
  }
  if (water_.empty()) return;
  Geometry geometry(NewWaterGeometry(device_.get(), &water_));
  ThrowOnError("creating the water");
  rtcSetGeometryMask(geometry.get(), kMaskWater);
  rtcCommitGeometry(geometry.get());
  rtcAttachGeometryByID(scene_.get(), geometry.get(), kWaterGeom);
  ThrowOnError("adding the water");
}

void RayCaster::PlaceMovers(double t, std::vector<PlacedMover>* placed) const {
  placed->clear();
  for (const MovingVehicle& m : movers_) {
    const MoverPose pose = MoverPoseAt(m, t);
    const double ground = terrain_.Height(pose.xy.x(), pose.xy.y());
    placed->push_back({Eigen::Vector3d(pose.xy.x(), pose.xy.y(), ground + 0.5 * m.size.z()),
                       static_cast<float>(std::cos(pose.yaw_rad)),
                       static_cast<float>(std::sin(pose.yaw_rad)), (0.5 * m.size).cast<float>(),
                       m.material});
  }
}

bool RayCaster::IntersectMover(const PlacedMover& m, const Eigen::Vector3d& origin,
                               const Eigen::Vector3f& direction, float tmax, float* t,
                               Eigen::Vector3f* normal) {
  // Into the mover's frame: x along its heading.
  const Eigen::Vector3f p = (origin - m.centre).cast<float>();
  const Eigen::Vector3f o(m.cos_yaw * p.x() + m.sin_yaw * p.y(),
                          -m.sin_yaw * p.x() + m.cos_yaw * p.y(), p.z());
  const Eigen::Vector3f d(m.cos_yaw * direction.x() + m.sin_yaw * direction.y(),
                          -m.sin_yaw * direction.x() + m.cos_yaw * direction.y(), direction.z());
  Eigen::Vector3f n;
  if (!RayBoxLocal(o, d, m.half, 0.0f, tmax, t, &n)) return false;
  *normal = Eigen::Vector3f(m.cos_yaw * n.x() - m.sin_yaw * n.y(),
                            m.sin_yaw * n.x() + m.cos_yaw * n.y(), n.z());
  return true;
}

void RayCaster::Finish(unsigned geom_id, unsigned prim_id, float tfar, const Eigen::Vector3f& ng,
                       const Eigen::Vector3d& origin, const Eigen::Vector3f& direction, float tmax,
                       uint64_t key, const std::vector<PlacedMover>& movers, RayHit* hit) const {
  RayHit h;
  if (geom_id != RTC_INVALID_GEOMETRY_ID) {
    h.hit = true;
    h.range = tfar;
    switch (geom_id) {
      case kTerrainGeom:
        h.material = Material::kAsphalt;
        h.normal = UnitFacing(ng, direction);
        break;
      case kObjectGeom:
        h.material = object_materials_[prim_id];
        h.normal = UnitFacing(ng, direction);
        break;
      case kCanopyGeom:
        h.material = Material::kFoliage;
        h.normal = FoliageNormal(key, prim_id, direction);
        break;
      default:
        h.material = Material::kWater;
        h.normal = UnitFacing(ng, direction);
        break;
    }
  }
  float nearest = h.hit ? h.range : tmax;
  for (const PlacedMover& m : movers) {
    float t;
    Eigen::Vector3f n;
    if (!IntersectMover(m, origin, direction, nearest, &t, &n)) continue;
    nearest = t;
    h.hit = true;
    h.range = t;
    h.material = m.material;
    h.normal = UnitFacing(n, direction);
  }
  *hit = h;
}

void RayCaster::Cast(const Eigen::Vector3d* origins, const Eigen::Vector3f* directions, int n,
                     double t, float tmax, const uint64_t* keys, RayHit* hits) const {
  if (n <= 0) return;
  std::vector<PlacedMover> movers;
  PlaceMovers(t, &movers);
  CastContext ctx;
  rtcInitIntersectContext(&ctx.base);
  ctx.keys = keys;
  switch (mode_) {
    case Mode::kPacket16:
      ctx.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      CastPackets(origins, directions, n, tmax, &ctx, movers, hits);
      break;
    case Mode::kSingle:
      CastSingle(origins, directions, n, tmax, &ctx, movers, hits);
      break;
    case Mode::kStream:
      ctx.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      CastStream(origins, directions, n, tmax, &ctx, movers, hits);
      break;
  }
}

bool RayCaster::Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                         double tmax, double t) const {
  if (!(tmax > 0.0)) return false;
  std::vector<PlacedMover> movers;
  PlaceMovers(t, &movers);
  const Eigen::Vector3f dir = direction.cast<float>();
  for (const PlacedMover& m : movers) {
    float t_hit;
    Eigen::Vector3f n;
    if (IntersectMover(m, origin, dir, static_cast<float>(tmax), &t_hit, &n)) return true;
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray;
  ray.org_x = static_cast<float>(origin.x());
  ray.org_y = static_cast<float>(origin.y());
  ray.org_z = static_cast<float>(origin.z());
  ray.dir_x = dir.x();
  ray.dir_y = dir.y();
  ray.dir_z = dir.z();
  ray.tnear = 0.0f;
  ray.tfar = static_cast<float>(tmax);
  ray.time = 0.0f;
  ray.mask = kMaskOpaque;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(scene_.get(), &ctx, &ray);
  return ray.tfar < 0.0f;
}

}  // namespace galio
