#include "sim/render/ray_packets.h"

#include <algorithm>

namespace ptisim::sim {
namespace {

// Copies ray k of `src` into lane `lane` of a SoA packet.
template <typename Packet>
void PackRay(const RTCRay& r, int lane, Packet* p) {
  p->org_x[lane] = r.org_x;
  p->org_y[lane] = r.org_y;
  p->org_z[lane] = r.org_z;
  p->tnear[lane] = r.tnear;
  p->dir_x[lane] = r.dir_x;
  p->dir_y[lane] = r.dir_y;
  p->dir_z[lane] = r.dir_z;
  p->time[lane] = r.time;
  p->tfar[lane] = r.tfar;
  p->mask[lane] = r.mask;
  p->id[lane] = r.id;
  p->flags[lane] = r.flags;
}

}  // namespace

void IntersectPackets16(RTCScene scene, std::vector<RTCRayHit>* rays) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const size_t n = rays->size();
  for (size_t begin = 0; begin < n; begin += 16) {
    const int count = static_cast<int>(std::min<size_t>(16, n - begin));
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[16];
    for (int lane = 0; lane < 16; ++lane) {
      valid[lane] = lane < count ? -1 : 0;
      if (lane >= count) continue;
      PackRay((*rays)[begin + lane].ray, lane, &packet.ray);
      packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene, &context, &packet);
    for (int lane = 0; lane < count; ++lane) {
      RTCRayHit& rh = (*rays)[begin + lane];
      rh.ray.tfar = packet.ray.tfar[lane];
      rh.hit.geomID = packet.hit.geomID[lane];
      rh.hit.primID = packet.hit.primID[lane];
      rh.hit.u = packet.hit.u[lane];
      rh.hit.v = packet.hit.v[lane];
      rh.hit.Ng_x = packet.hit.Ng_x[lane];
      rh.hit.Ng_y = packet.hit.Ng_y[lane];
      rh.hit.Ng_z = packet.hit.Ng_z[lane];
      rh.hit.instID[0] = packet.hit.instID[0][lane];
    }
  }
}

void OccludedPackets16(RTCScene scene, std::vector<RTCRay>* rays) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const size_t n = rays->size();
  for (size_t begin = 0; begin < n; begin += 16) {
    const int count = static_cast<int>(std::min<size_t>(16, n - begin));
    alignas(64) RTCRay16 packet;
    alignas(64) int valid[16];
    for (int lane = 0; lane < 16; ++lane) {
      valid[lane] = lane < count ? -1 : 0;
      if (lane < count) PackRay((*rays)[begin + lane], lane, &packet);
    }
    rtcOccluded16(valid, scene, &context, &packet);
    for (int lane = 0; lane < count; ++lane)
      (*rays)[begin + lane].tfar = packet.tfar[lane];
  }
}

}  // namespace ptisim::sim
