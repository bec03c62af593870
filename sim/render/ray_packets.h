#pragma once
// Internal to sim/render: traces rays kept in AoS arrays (RTCRayHit/RTCRay)
// as SoA packets of 16, the width Embree traverses fastest for coherent rays
// (camera rays of a 4x4 pixel block, shadow rays towards the sun).

#include <vector>

#include <embree3/rtcore.h>

namespace ptisim::sim {

// rtcIntersect16 over `rays` in order, 16 at a time; results written back.
void IntersectPackets16(RTCScene scene, std::vector<RTCRayHit>* rays);
// rtcOccluded16: an occluded ray gets tfar = -inf, as rtcOccluded1 does.
void OccludedPackets16(RTCScene scene, std::vector<RTCRay>* rays);

}  // namespace ptisim::sim
