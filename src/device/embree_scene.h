// embree_scene.h: the native device's ray queries through Embree 3, built from a compiled
// scene's triangles in the order of `tris`, so that a hit names the same triangle as
// rayfilm's own BVH would (rf_bvh.h routes a host scene view's queries here when its `engine`
// is set).
#pragma once
#include <cstddef>

#include "scene/scene.h"
#include "shared/rf_bvh.h"

struct RTCSceneTy;    // Embree's scene handle (RTCScene)
struct EmbreeEngine;  // the RfRayEngine it injects into scene views (embree_scene.cpp)

namespace rf {

class EmbreeScene {
 public:
  // Builds the acceleration structure. Throws DeviceError when Embree fails. Queries skip
  // emitters by ray masks where this Embree has them; skip_by_masks = false takes the context
  // filter that an Embree without them needs (so that tests cover that path too).
  explicit EmbreeScene(const CompiledScene& cs, bool skip_by_masks = true);
  // Whether queries skip emitters by ray masks.
  bool skips_by_masks() const;
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // What RfSceneView.engine points to.
  const struct RfRayEngine* engine() const;
  // The Embree scene itself (benchmarks of Embree's packet queries); geometry 1 holds the
  // emitters.
  ::RTCSceneTy* rtc_scene() const;
  // n queries at once, as Embree's 8-wide packets (rtcIntersect8 / rtcOccluded8) of
  // consecutive rays, with the contract of RfRayEngine::query (rf_bvh.h) for each: segments (tmin[i],
  // tmax[i]) along d[i] from o[i]; any_hit: hits[i].tri >= 0 when the segment is blocked;
  // skip_emitters: emitters are passed through. The native device's wavefront of camera paths
  // traces each stage's rays this way (docs/devices.md, "Packets").
  void query(size_t n, const float3* o, const float3* d, const float* tmin, const float* tmax, bool any_hit,
             bool skip_emitters, RfHit* hits) const;
  double build_seconds() const { return m_build_seconds; }
  // Host memory of the vertex and index buffers and of the triangle maps (Embree's own BVH
  // memory is not reported by its API).
  size_t bytes() const { return m_bytes; }

 private:
  struct EmbreeEngine* m_engine = nullptr;
  double m_build_seconds = 0;
  size_t m_bytes = 0;
};

}  // namespace rf
