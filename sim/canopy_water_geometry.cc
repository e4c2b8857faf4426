// Callbacks of the canopy and water user geometries. Embree may call them with one ray or a
// packet of N; lanes with valid[i] == 0 must be left untouched.
#include "sim/canopy_water_geometry.h"

#include <cmath>

#include "sensor_models/random.h"
#include "sim/ray_shapes.h"

namespace galio {
namespace {

struct LaneRay {
  Eigen::Vector3d o, d;
  double tnear, tfar;
};

LaneRay ReadLane(RTCRayN* ray, unsigned n, unsigned i) {
  return {
      Eigen::Vector3d(RTCRayN_org_x(ray, n, i), RTCRayN_org_y(ray, n, i), RTCRayN_org_z(ray, n, i)),
      Eigen::Vector3d(RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i), RTCRayN_dir_z(ray, n, i)),
      RTCRayN_tnear(ray, n, i), RTCRayN_tfar(ray, n, i)};
}

void WriteHit(const RTCIntersectFunctionNArguments* args, unsigned i, float t,
              const Eigen::Vector3d& ng) {
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
  RTCRayN_tfar(ray, args->N, i) = t;
  RTCHitN_Ng_x(hit, args->N, i) = static_cast<float>(ng.x());
  RTCHitN_Ng_y(hit, args->N, i) = static_cast<float>(ng.y());
  RTCHitN_Ng_z(hit, args->N, i) = static_cast<float>(ng.z());
  RTCHitN_u(hit, args->N, i) = 0.0f;
  RTCHitN_v(hit, args->N, i) = 0.0f;
  RTCHitN_primID(hit, args->N, i) = args->primID;
  RTCHitN_geomID(hit, args->N, i) = args->geomID;
  for (unsigned l = 0; l < RTC_MAX_INSTANCE_LEVEL_COUNT; ++l) {
    RTCHitN_instID(hit, args->N, i, l) = args->context->instID[l];
  }
}

void CanopyBounds(const RTCBoundsFunctionArguments* args) {
  const auto& c =
      (*static_cast<const std::vector<CanopyShape>*>(args->geometryUserPtr))[args->primID];
  RTCBounds* b = args->bounds_o;
  b->lower_x = static_cast<float>(c.centre.x() - c.radii.x());
  b->lower_y = static_cast<float>(c.centre.y() - c.radii.y());
  b->lower_z = static_cast<float>(c.centre.z() - c.radii.z());
  b->upper_x = static_cast<float>(c.centre.x() + c.radii.x());
  b->upper_y = static_cast<float>(c.centre.y() + c.radii.y());
  b->upper_z = static_cast<float>(c.centre.z() + c.radii.z());
}

void CanopyIntersect(const RTCIntersectFunctionNArguments* args) {
  const auto& c =
      (*static_cast<const std::vector<CanopyShape>*>(args->geometryUserPtr))[args->primID];
  const auto* ctx = reinterpret_cast<const CastContext*>(args->context);
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const LaneRay r = ReadLane(ray, args->N, i);
    double t0, t1;
    if (!RayEllipsoid(r.o, r.d, c.centre, c.radii, &t0, &t1)) continue;
    const double entry = std::max(t0, r.tnear);
    if (t1 <= entry) continue;
    const unsigned id = RTCRayN_id(ray, args->N, i);
    const uint64_t key = ctx->keys != nullptr ? ctx->keys[id] : id;
    const double t = entry + FoliageFreePath(key, args->primID, c.mean_free_path_m);
    if (t < t1 && t < r.tfar) WriteHit(args, i, static_cast<float>(t), -r.d);
  }
}

void CanopyOccluded(const RTCOccludedFunctionNArguments* args) {
  const auto& c =
      (*static_cast<const std::vector<CanopyShape>*>(args->geometryUserPtr))[args->primID];
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const LaneRay r = ReadLane(args->ray, args->N, i);
    double t0, t1;
    if (!RayEllipsoid(r.o, r.d, c.centre, c.radii, &t0, &t1)) continue;
    if (t1 > r.tnear && t0 < r.tfar) RTCRayN_tfar(args->ray, args->N, i) = -INFINITY;
  }
}

void WaterBounds(const RTCBoundsFunctionArguments* args) {
  const auto& w =
      (*static_cast<const std::vector<WaterShape>*>(args->geometryUserPtr))[args->primID];
  // A millimetre of thickness keeps the box from being degenerate in z.
  RTCBounds* b = args->bounds_o;
  b->lower_x = static_cast<float>(w.min_xy.x());
  b->lower_y = static_cast<float>(w.min_xy.y());
  b->lower_z = static_cast<float>(w.level_m - 1e-3);
  b->upper_x = static_cast<float>(w.max_xy.x());
  b->upper_y = static_cast<float>(w.max_xy.y());
  b->upper_z = static_cast<float>(w.level_m + 1e-3);
}

void WaterIntersect(const RTCIntersectFunctionNArguments* args) {
  const auto& w =
      (*static_cast<const std::vector<WaterShape>*>(args->geometryUserPtr))[args->primID];
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const LaneRay r = ReadLane(ray, args->N, i);
    if (r.d.z() == 0.0) continue;
    const double t = (w.level_m - r.o.z()) / r.d.z();
    if (!(t > r.tnear && t < r.tfar)) continue;
    const Eigen::Vector3d p = r.o + t * r.d;
    if (!PointInPolygon(w.polygon, p.x(), p.y())) continue;
    WriteHit(args, i, static_cast<float>(t), Eigen::Vector3d::UnitZ());
  }
}

void WaterOccluded(const RTCOccludedFunctionNArguments*) {}

RTCGeometry NewUserGeometry(RTCDevice device, size_t count, void* shapes, RTCBoundsFunction bounds,
                            RTCIntersectFunctionN intersect, RTCOccludedFunctionN occluded) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  if (geometry == nullptr) return nullptr;
  rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned>(count));
  rtcSetGeometryUserData(geometry, shapes);
  rtcSetGeometryBoundsFunction(geometry, bounds, shapes);
  rtcSetGeometryIntersectFunction(geometry, intersect);
  rtcSetGeometryOccludedFunction(geometry, occluded);
  return geometry;
}

}  // namespace

double FoliageFreePath(uint64_t key, uint32_t tree, double mean_free_path_m) {
  const double u = HashUniform(HashCombine(key, tree));
  return -mean_free_path_m * std::log1p(-u);
}

Eigen::Vector3f FoliageNormal(uint64_t key, uint32_t tree, const Eigen::Vector3f& direction) {
  // Isotropic direction by Marsaglia's method (1972): (x, y) uniform in the unit disc, s = x^2 +
  // y^2, gives (2 x sqrt(1 - s), 2 y sqrt(1 - s), 1 - 2 s) uniform on the sphere; the disc point
  // comes from the two 32-bit halves of a hash, redrawn in the 21 % of cases outside the disc.
  // The hash seeds differ from the free path's.
  const uint64_t base = HashCombine(HashCombine(key, tree), 0x6c656166ULL);  // "leaf"
  constexpr double kScale = 1.0 / 2147483648.0;  // 2^-31: 32-bit halves to (-1, 1)
  for (uint64_t attempt = 0;; ++attempt) {
    const uint64_t bits = Mix64(base + attempt * 0x9e3779b97f4a7c15ULL);
    const double x = (static_cast<double>(bits >> 32) + 0.5) * kScale - 1.0;
    const double y = (static_cast<double>(bits & 0xffffffffULL) + 0.5) * kScale - 1.0;
    const double s = x * x + y * y;
    if (s >= 1.0) continue;
    const double r = 2.0 * std::sqrt(1.0 - s);
    const Eigen::Vector3f n(static_cast<float>(x * r), static_cast<float>(y * r),
                            static_cast<float>(1.0 - 2.0 * s));
    return n.dot(direction) > 0.0f ? Eigen::Vector3f(-n) : n;
  }
}

RTCGeometry NewCanopyGeometry(RTCDevice device, const std::vector<CanopyShape>* canopies) {
  return NewUserGeometry(device, canopies->size(), const_cast<std::vector<CanopyShape>*>(canopies),
                         CanopyBounds, CanopyIntersect, CanopyOccluded);
}

RTCGeometry NewWaterGeometry(RTCDevice device, const std::vector<WaterShape>* water) {
  return NewUserGeometry(device, water->size(), const_cast<std::vector<WaterShape>*>(water),
                         WaterBounds, WaterIntersect, WaterOccluded);
}

}  // namespace galio
