#include "device/embree_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "device/device_error.h"
#include "shared/rf_bvh.h"

// The engine behind RfSceneView.engine: two Embree geometries, the triangles that emit (id 1)
// and the rest (id 0). A query that skips emitters (Mitsuba's hide_emitters lets camera rays
// pass through them) leaves geometry 1 out by its ray mask. An Embree built without ray masks
// ignores them: there such a query carries a context filter that rejects geometry 1 instead,
// and the scene is built to call filters (a flag that costs every query 1.8 % of pt's cycles,
// so it is set only there).
struct EmbreeEngine : RfRayEngine {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  bool masks = false;          // emitters skipped by ray masks, else by the context filter
  std::vector<int> tri_of[2];  // geometry id, primitive id -> index into CompiledScene::tris
  ~EmbreeEngine() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

constexpr unsigned kEmitterGeometry = 1;
// Geometry masks: a ray sees the geometries whose mask shares a bit with its own.
constexpr unsigned kSurfaceMask = 1u, kEmitterMask = 2u, kAllMask = 0xFFFFFFFFu;

void skip_emitters_filter(const RTCFilterFunctionNArguments* args) {
  for (unsigned i = 0; i < args->N; ++i)
    if (RTCHitN_geomID(args->hit, args->N, i) == kEmitterGeometry) args->valid[i] = 0;
}

unsigned ray_mask(bool skip_emitters) { return skip_emitters ? kSurfaceMask : kAllMask; }
// The context of a query: the filter only where masks cannot skip the emitters.
void init_context(const EmbreeEngine* engine, bool skip_emitters, RTCIntersectContext* ctx) {
  rtcInitIntersectContext(ctx);
  if (skip_emitters && !engine->masks) ctx->filter = skip_emitters_filter;
}

std::string embree_error_text(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "this CPU is not supported";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
    default:
      return "unknown error";
  }
}

void check(RTCDevice dev, const char* what) {
  RTCError e = rtcGetDeviceError(dev);
  if (e != RTC_ERROR_NONE) throw rf::DeviceError(std::string("Embree: ") + what + ": " + embree_error_text(e));
}

}  // namespace

// RfRayEngine::query for an EmbreeEngine.
RfHit embree_query(const RfRayEngine* base, float3 o, float3 d, float tmin, float tmax, int any_hit,
                   int skip_emitters) {
  const EmbreeEngine* engine = static_cast<const EmbreeEngine*>(base);
  RTCIntersectContext ctx;
  init_context(engine, skip_emitters != 0, &ctx);
  const unsigned mask = ray_mask(skip_emitters != 0);
  RfHit hit;
  hit.t = tmax;
  hit.tri = -1;
  hit.b1 = 0.0f;
  hit.b2 = 0.0f;
  if (any_hit) {
    RTCRay ray;
    ray.org_x = o.x, ray.org_y = o.y, ray.org_z = o.z;
    ray.dir_x = d.x, ray.dir_y = d.y, ray.dir_z = d.z;
    ray.tnear = tmin;
    ray.tfar = tmax;
    ray.time = 0.0f;
    ray.mask = mask;
    ray.id = 0;
    ray.flags = 0;
    rtcOccluded1(engine->scene, &ctx, &ray);
    if (ray.tfar < 0.0f) hit.tri = 0;  // occluded: any triangle will do (callers test tri >= 0)
    return hit;
  }
  RTCRayHit rh;
  rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
  rh.ray.tnear = tmin;
  rh.ray.tfar = tmax;
  rh.ray.time = 0.0f;
  rh.ray.mask = mask;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(engine->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.t = rh.ray.tfar;
  hit.tri = engine->tri_of[rh.hit.geomID][rh.hit.primID];
  hit.b1 = rh.hit.u;  // Embree's u, v weigh vertices 1 and 2, as rayfilm's b1, b2 do
  hit.b2 = rh.hit.v;
  return hit;
}

namespace rf {

void EmbreeScene::query(size_t n, const float3* o, const float3* d, const float* tmin, const float* tmax, bool any_hit,
                        bool skip_emitters, RfHit* hits) const {
  constexpr size_t kLanes = 8;
  RTCIntersectContext ctx;
  init_context(m_engine, skip_emitters, &ctx);
  const unsigned mask = ray_mask(skip_emitters);
  // The fields Embree reads and never writes are set once; each packet then moves only its rays.
  alignas(32) int valid[kLanes];
  alignas(32) RTCRayHit8 rh;
  for (size_t k = 0; k < kLanes; ++k) {
    rh.ray.time[k] = 0.0f;
    rh.ray.mask[k] = mask, rh.ray.id[k] = 0, rh.ray.flags[k] = 0;
  }
  for (size_t i = 0; i < n; i += kLanes) {
    const size_t lanes = std::min(kLanes, n - i);
    for (size_t k = 0; k < lanes; ++k) {
      const size_t j = i + k;
      rh.ray.org_x[k] = o[j].x, rh.ray.org_y[k] = o[j].y, rh.ray.org_z[k] = o[j].z;
      rh.ray.dir_x[k] = d[j].x, rh.ray.dir_y[k] = d[j].y, rh.ray.dir_z[k] = d[j].z;
      rh.ray.tnear[k] = tmin[j], rh.ray.tfar[k] = tmax[j];
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      valid[k] = -1;
    }
    for (size_t k = lanes; k < kLanes; ++k) {  // the tail's idle lanes repeat its last ray
      rh.ray.org_x[k] = rh.ray.org_x[k - 1], rh.ray.org_y[k] = rh.ray.org_y[k - 1],
      rh.ray.org_z[k] = rh.ray.org_z[k - 1];
      rh.ray.dir_x[k] = rh.ray.dir_x[k - 1], rh.ray.dir_y[k] = rh.ray.dir_y[k - 1],
      rh.ray.dir_z[k] = rh.ray.dir_z[k - 1];
      rh.ray.tnear[k] = rh.ray.tnear[k - 1], rh.ray.tfar[k] = rh.ray.tfar[k - 1];
      valid[k] = 0;
    }
    if (any_hit)
      rtcOccluded8(valid, m_engine->scene, &ctx, &rh.ray);
    else
      rtcIntersect8(valid, m_engine->scene, &ctx, &rh);
    RfHit* out = hits + i;
    if (any_hit) {
      for (size_t k = 0; k < lanes; ++k) {
        // occluded: any triangle will do (callers test tri >= 0)
        out[k] = RfHit{tmax[i + k], 0.0f, 0.0f, rh.ray.tfar[k] < 0.0f ? 0 : -1};
      }
      continue;
    }
    for (size_t k = 0; k < lanes; ++k) {
      const unsigned g = rh.hit.geomID[k];
      out[k] = g == RTC_INVALID_GEOMETRY_ID
                   ? RfHit{tmax[i + k], 0.0f, 0.0f, -1}
                   : RfHit{rh.ray.tfar[k], rh.hit.u[k], rh.hit.v[k], m_engine->tri_of[g][rh.hit.primID[k]]};
    }
  }
}

EmbreeScene::EmbreeScene(const CompiledScene& cs, bool skip_by_masks) {
  auto t0 = std::chrono::steady_clock::now();
  auto engine = std::make_unique<EmbreeEngine>();
  engine->query = embree_query;
  // RAYFILM_EMBREE_CONFIG: Embree's own configuration string (e.g. "verbose=1", "isa=avx2")
  engine->device = rtcNewDevice(std::getenv("RAYFILM_EMBREE_CONFIG"));
  if (!engine->device) throw DeviceError("Embree: could not create a device: " + embree_error_text(rtcGetDeviceError(nullptr)));
  RTCDevice dev = engine->device;
  engine->scene = rtcNewScene(dev);
  // High quality, as Mitsuba 3 builds its Embree scenes: on dense.xml (1M triangles) the build
  // takes 0.72 s instead of medium's 0.39 s, and path tracing executes 5.9 % fewer cycles
  // (cachegrind's instructions and mispredicted branches, 2026-12-24; docs/devices.md).
  rtcSetSceneBuildQuality(engine->scene, RTC_BUILD_QUALITY_HIGH);
  engine->masks = skip_by_masks && rtcGetDeviceProperty(dev, RTC_DEVICE_PROPERTY_RAY_MASK_SUPPORTED) != 0;
  if (!engine->masks) rtcSetSceneFlags(engine->scene, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  check(dev, "rtcNewScene");
  const size_t n = cs.tris.size();
  for (int emitting = 0; emitting < 2; ++emitting) {
    std::vector<int>& tris = engine->tri_of[emitting];
    for (size_t i = 0; i < n; ++i)
      if ((tri_light(cs.tris[i]) >= 0) == (emitting == 1)) tris.push_back(static_cast<int>(i));
    if (tris.empty()) continue;  // ids 0 and 1 keep their meaning: a missing one is never hit
    const size_t m = tris.size();
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    // 3 vertices per triangle, unshared, copied from the meshes' own positions: triangles
    // that share a vertex give Embree the same coordinates, so its watertight test holds.
    // (Embree may read 16 bytes from the last vertex: one float of padding.)
    float* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * m + 1));
    unsigned* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m));
    check(dev, "geometry buffers");
    for (size_t k = 0; k < m; ++k) {
      const float* p = &cs.positions[9 * static_cast<size_t>(tris[k])];
      for (int c = 0; c < 9; ++c) v[9 * k + c] = p[c];
      idx[3 * k] = static_cast<unsigned>(3 * k);
      idx[3 * k + 1] = static_cast<unsigned>(3 * k + 1);
      idx[3 * k + 2] = static_cast<unsigned>(3 * k + 2);
    }
    v[9 * m] = v[9 * m + 1] = v[9 * m + 2] = 0.0f;
    rtcSetGeometryMask(g, emitting ? kEmitterMask : kSurfaceMask);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(engine->scene, g, emitting ? kEmitterGeometry : 0u);
    rtcReleaseGeometry(g);
    check(dev, "triangle geometry");
    m_bytes += (3 * m + 1) * 3 * sizeof(float) + m * 3 * sizeof(unsigned) + m * sizeof(int);
  }
  rtcCommitScene(engine->scene);
  check(dev, "building the scene");
  m_engine = engine.release();
  m_build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

EmbreeScene::~EmbreeScene() { delete m_engine; }

RTCScene EmbreeScene::rtc_scene() const { return m_engine->scene; }

const RfRayEngine* EmbreeScene::engine() const { return m_engine; }

bool EmbreeScene::skips_by_masks() const { return m_engine->masks; }

}  // namespace rf
