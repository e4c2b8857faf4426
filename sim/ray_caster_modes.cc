// The three ways RayCaster::Cast can drive Embree: 16-wide packets, one ray at a time, or a
// stream of single rays. All produce the same hits; they differ only in speed.
#include <algorithm>

#include "sim/ray_caster.h"

namespace galio {
namespace {

void FillRay(const Eigen::Vector3d& o, const Eigen::Vector3f& d, float tmax, unsigned id,
             unsigned mask, RTCRayHit* rh) {
  rh->ray.org_x = static_cast<float>(o.x());
  rh->ray.org_y = static_cast<float>(o.y());
  rh->ray.org_z = static_cast<float>(o.z());
  rh->ray.dir_x = d.x();
  rh->ray.dir_y = d.y();
  rh->ray.dir_z = d.z();
  rh->ray.tnear = 0.0f;
  rh->ray.tfar = tmax;
  rh->ray.time = 0.0f;
  rh->ray.mask = mask;
  rh->ray.id = id;
  rh->ray.flags = 0;
  rh->hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace

void RayCaster::CastPackets(const Eigen::Vector3d* origins, const Eigen::Vector3f* directions,
                            int n, float tmax, CastContext* ctx,
                            const std::vector<PlacedMover>& movers, RayHit* hits) const {
  for (int start = 0; start < n; start += 16) {
    const int m = std::min(16, n - start);
    alignas(64) int valid[16];
    RTCRayHit16 rh;
    for (int i = 0; i < 16; ++i) {
      // Unused lanes repeat the first ray so they hold finite values.
      const int k = start + (i < m ? i : 0);
      valid[i] = i < m ? -1 : 0;
      rh.ray.org_x[i] = static_cast<float>(origins[k].x());
      rh.ray.org_y[i] = static_cast<float>(origins[k].y());
      rh.ray.org_z[i] = static_cast<float>(origins[k].z());
      rh.ray.dir_x[i] = directions[k].x();
      rh.ray.dir_y[i] = directions[k].y();
      rh.ray.dir_z[i] = directions[k].z();
      rh.ray.tnear[i] = 0.0f;
      rh.ray.tfar[i] = tmax;
      rh.ray.time[i] = 0.0f;
      rh.ray.mask[i] = kMaskAll;
      rh.ray.id[i] = static_cast<unsigned>(k);
      rh.ray.flags[i] = 0;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene_.get(), &ctx->base, &rh);
    for (int i = 0; i < m; ++i) {
      const int k = start + i;
      Finish(rh.hit.geomID[i], rh.hit.primID[i], rh.ray.tfar[i],
             Eigen::Vector3f(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]), origins[k],
             directions[k], tmax, ctx->keys ? ctx->keys[k] : k, movers, &hits[k]);
    }
  }
}

void RayCaster::CastSingle(const Eigen::Vector3d* origins, const Eigen::Vector3f* directions, int n,
                           float tmax, CastContext* ctx, const std::vector<PlacedMover>& movers,
                           RayHit* hits) const {
  for (int k = 0; k < n; ++k) {
    RTCRayHit rh;
    FillRay(origins[k], directions[k], tmax, static_cast<unsigned>(k), kMaskAll, &rh);
    rtcIntersect1(scene_.get(), &ctx->base, &rh);
    Finish(rh.hit.geomID, rh.hit.primID, rh.ray.tfar,
           Eigen::Vector3f(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), origins[k], directions[k], tmax,
           ctx->keys ? ctx->keys[k] : k, movers, &hits[k]);
  }
}

void RayCaster::CastStream(const Eigen::Vector3d* origins, const Eigen::Vector3f* directions, int n,
                           float tmax, CastContext* ctx, const std::vector<PlacedMover>& movers,
                           RayHit* hits) const {
  constexpr int kChunk = 64;
  for (int start = 0; start < n; start += kChunk) {
    const int m = std::min(kChunk, n - start);
    RTCRayHit rh[kChunk];
    for (int i = 0; i < m; ++i) {
      FillRay(origins[start + i], directions[start + i], tmax, static_cast<unsigned>(start + i),
              kMaskAll, &rh[i]);
    }
    rtcIntersect1M(scene_.get(), &ctx->base, rh, static_cast<unsigned>(m), sizeof(RTCRayHit));
    for (int i = 0; i < m; ++i) {
      const int k = start + i;
      Finish(rh[i].hit.geomID, rh[i].hit.primID, rh[i].ray.tfar,
             Eigen::Vector3f(rh[i].hit.Ng_x, rh[i].hit.Ng_y, rh[i].hit.Ng_z), origins[k],
             directions[k], tmax, ctx->keys ? ctx->keys[k] : k, movers, &hits[k]);
    }
  }
}

}  // namespace galio
