#include "device/native_passes.h"

#include <algorithm>
#include <map>
#include <mutex>

#include "device/embree_scene.h"
#include "shared/rf_lt.h"
#include "shared/rf_mlt.h"
#include "shared/rf_pt.h"

namespace rf {
namespace {

// Paths per wavefront (pt_trace, the light passes): a wave's state, about 70 KB for camera
// paths, stays in a core's L2 cache; 128 and 512 measured the same (docs/devices.md).
constexpr uint32_t kWave = 256;

// `flatten` inlines the calls in a function's body into it (clang 14: one level deep), which
// the stage wrappers below need. GCC inlines recursively: this file then took 55 s and 920 MB
// to compile instead of 8 s, for a 4x larger object, so GCC builds go without it. (clang 19
// counted 1.5 % fewer cycles with it than without, both above clang 14's: docs/devices.md.)
#if defined(__clang__)
#define RF_FLATTEN __attribute__((flatten))
#else
#define RF_FLATTEN
#endif

// The vertex stages with the integrator's constant arguments folded in: pt's and ibpt's
// camera vertex (with_lt 0 or 1), lt's and ibpt's light vertex (mis). `flatten` inlines the
// shared stage into each, so the compiler drops the other integrator's branches; with the
// stages' hot helpers RF_FN_HOT, cachegrind counted 9 % fewer cycles per pt sample and 7 %
// per lt path on cornell.xml (docs/devices.md, "Counted, not timed").
template <int WithLt>
RF_FLATTEN void camera_vertex(const RfSceneView* sc, const RfCamera* cam, RfHit h, RfPtPath* p, RfSampler* smp,
                              int max_depth, int rr_depth, int hide_emitters) {
  pt_path_vertex(sc, cam, h, p, smp, max_depth, rr_depth, WithLt, hide_emitters, 0);
}
template <int Mis>
RF_FLATTEN void light_vertex(const RfSceneView* sc, const RfCamera* cam, RfSampler* smp, int max_depth, int rr_depth,
                             int hide_emitters, bool start, RfLightPath* st, RfHit h, RfLtConnection* c) {
  if (start)  // h is not read: the start has no ray traced yet
    lt_start_vertex(sc, cam, smp, Mis, max_depth, hide_emitters, 0, st, c);
  else
    lt_vertex(sc, cam, smp, Mis, max_depth, rr_depth, hide_emitters, 0, st, h, c);
}

// A worker's wavefront state (pt_trace, the light passes), in the backend's per-thread
// scratch: as thread_local it made LeakSanitizer's tracer crash at exit in the sanitizer build.
struct CameraWave {
  RfPtPath path[kWave];
  RfSampler smp[kWave];
  RfCameraRay ray[kWave];
  uint32_t live[kWave];  // the paths still tracing, then those with a shadow ray
  float3 o[kWave], d[kWave];
  float tmin[kWave], tmax[kWave];
  RfHit hit[kWave];
};
struct LightWave {
  uint32_t live[kWave];
  RfSampler smp[kWave];
  RfLtConnection conn[kWave];
  float3 o[kWave], d[kWave];
  float tmin[kWave], tmax[kWave];
  RfHit hit[kWave];
};

// The camera paths of batch items [b, e) (at most kWave) as a wavefront: rf_pt.h's stages
// over all of them, each stage's rays (closest hits, then the light samples' shadow rays)
// traced together as Embree packets. The paths move in step (every live path has traced as
// many segments), so one stage's queries share their kind. Records as pt_sample's (pt_trace).
// flatten: the sampler, camera-ray and record helpers inlined (0.5 % of pt's cycles)
RF_FLATTEN void camera_wave(const NativePassArgs& a, CameraWave& wv, uint32_t b, uint32_t e) {
  const RfBatchParams& bp = a.launch->bp;
  const RfCamera& cam = *a.camera;
  const uint32_t n = e - b;
  uint32_t live = 0;
  for (uint32_t k = 0; k < n; ++k) {
    const uint32_t local = a.order ? a.order[b + k] : b + k;
    wv.smp[k] = scene_sampler(a.view, bp.index_base + local, bp.seed, RF_PT_FIRST_DIM);
    const float2 pos = image_position_of(&wv.smp[k], bp.random_image, cam.width, cam.height);
    wv.ray[k] = pt_camera_ray(&cam, pos, &wv.smp[k]);
    wv.path[k] = pt_path_begin(wv.ray[k].o, wv.ray[k].d);
    if (bp.max_depth > 0) wv.live[live++] = k;
  }
  while (live > 0) {
    const bool skip = pt_path_skips_emitters(&wv.path[wv.live[0]], bp.hide_emitters);
    for (uint32_t i = 0; i < live; ++i) {
      const RfPtPath& p = wv.path[wv.live[i]];
      const float2 seg = pt_path_segment(&cam, &p);
      wv.o[i] = p.o, wv.d[i] = p.d, wv.tmin[i] = seg.x, wv.tmax[i] = seg.y;
    }
    a.rays->query(live, wv.o, wv.d, wv.tmin, wv.tmax, false, skip, wv.hit);
    for (uint32_t i = 0; i < live; ++i) pt_path_expect(&wv.path[wv.live[i]], &wv.smp[wv.live[i]]);
    uint32_t shadows = 0;
    for (uint32_t i = 0; i < live; ++i) {
      RfPtPath& p = wv.path[wv.live[i]];
      if (bp.mis)
        camera_vertex<1>(a.view, &cam, wv.hit[i], &p, &wv.smp[wv.live[i]], bp.max_depth, bp.rr_depth,
                         bp.hide_emitters);
      else
        camera_vertex<0>(a.view, &cam, wv.hit[i], &p, &wv.smp[wv.live[i]], bp.max_depth, bp.rr_depth,
                         bp.hide_emitters);
      if (p.shadow) {
        wv.o[shadows] = p.shadow_o, wv.d[shadows] = p.shadow_d, wv.tmin[shadows] = 0.0f;
        wv.tmax[shadows] = p.shadow_len;
        wv.live[shadows++] = wv.live[i];  // i >= shadows: the entry is read before it is overwritten
      }
    }
    // the live list now begins with the paths that have a shadow ray; rebuild it after
    a.rays->query(shadows, wv.o, wv.d, wv.tmin, wv.tmax, true, false, wv.hit);
    for (uint32_t i = 0; i < shadows; ++i) pt_path_shadow(&wv.path[wv.live[i]], wv.hit[i].tri >= 0);
    live = 0;
    for (uint32_t k = 0; k < n; ++k)
      if (wv.path[k].alive) wv.live[live++] = k;
  }
  for (uint32_t k = 0; k < n; ++k) a.records[b + k] = pt_record(wv.path[k].L, wv.ray[k]);
}

bool pt_trace(const NativePassArgs& a, uint32_t b, uint32_t e, int thread) {
  CameraWave& wv = a.scratch_as<CameraWave>(thread);
  for (uint32_t w = b; w < e; w += kWave) camera_wave(a, wv, w, std::min(e, w + kWave));
  return false;
}

// The start (bounce 0) or one bounce of light paths [b, e) (at most kWave): a bounce's rays
// as Embree packets, rf_lt.h's stage for each path, then the camera connections' visibility
// as packets. Records as lt_start's and lt_bounce's; returns whether a path is still alive.
RF_FLATTEN bool light_wave(const NativePassArgs& a, LightWave& wv, bool start, uint32_t b, uint32_t e) {
  const RfBatchParams& bp = a.launch->bp;
  RfLightPath* paths = a.buffer<RfLightPath>(0);
  uint32_t live = 0;
  for (uint32_t j = b; j < e; ++j) {
    a.records[j] = record_empty();
    const RfLightPath& st = paths[j];
    if (!start && !st.alive) continue;
    if (!start) wv.o[live] = f4_xyz(st.o), wv.d[live] = f4_xyz(st.d), wv.tmin[live] = 0.0f, wv.tmax[live] = RF_INF;
    wv.live[live++] = j;
  }
  if (!start) a.rays->query(live, wv.o, wv.d, wv.tmin, wv.tmax, false, false, wv.hit);
  for (uint32_t i = 0; i < live; ++i) {
    const uint32_t j = wv.live[i];
    if (start) {
      wv.smp[i] = lt_sampler(a.view, bp.index_base + j, bp.seed);
      lt_start_expect(&wv.smp[i]);
    } else {
      wv.smp[i] = lt_sampler(a.view, paths[j].index, bp.seed);
      lt_vertex_expect(&paths[j], &wv.smp[i]);
    }
  }
  uint32_t conns = 0;
  bool alive = false;
  for (uint32_t i = 0; i < live; ++i) {
    const uint32_t j = wv.live[i];
    RfLightPath& st = paths[j];
    RfLtConnection& c = wv.conn[conns];
    if (bp.mis)
      light_vertex<1>(a.view, a.camera, &wv.smp[i], bp.max_depth, bp.rr_depth, bp.hide_emitters, start, &st,
                      wv.hit[i], &c);
    else
      light_vertex<0>(a.view, a.camera, &wv.smp[i], bp.max_depth, bp.rr_depth, bp.hide_emitters, start, &st,
                      wv.hit[i], &c);
    alive = alive || st.alive;
    if (!c.pending) continue;
    wv.o[conns] = c.o, wv.d[conns] = c.d, wv.tmin[conns] = c.tmin, wv.tmax[conns] = c.tmax;
    wv.live[conns++] = j;  // conns <= i: entry i is read before it is overwritten
  }
  a.rays->query(conns, wv.o, wv.d, wv.tmin, wv.tmax, true, bp.hide_emitters != 0, wv.hit);
  for (uint32_t i = 0; i < conns; ++i) a.records[wv.live[i]] = lt_connection_record(&wv.conn[i], wv.hit[i].tri >= 0);
  return alive;
}

template <bool Start>
bool light_pass(const NativePassArgs& a, uint32_t b, uint32_t e, int thread) {
  LightWave& wv = a.scratch_as<LightWave>(thread);
  bool alive = false;
  for (uint32_t w = b; w < e; w += kWave) alive = light_wave(a, wv, Start, w, std::min(e, w + kWave)) || alive;
  return alive;
}

// The Markov chains' passes (rf_mlt.cl's kernels, item for item; state in chain_passes' order).
bool mlt_bootstrap(const NativePassArgs& a, uint32_t b, uint32_t e, int) {
  const RfBatchParams& bp = a.launch->bp;
  const RfChainParams& cp = a.launch->cp;
  const RfChainRender r = mlt_chain_render(bp);
  float4* scratch = a.buffer<float4>(0);
  float* values = a.buffer<float>(1);
  for (uint32_t j = b; j < e; ++j)
    values[j] = mlt_bootstrap_item(a.view, a.camera, r, bp.seed, &cp, bp.index_base + j,
                                   scratch + static_cast<size_t>(j) * cp.records);
  return false;
}

bool mlt_start(const NativePassArgs& a, uint32_t b, uint32_t e, int) {
  const RfBatchParams& bp = a.launch->bp;
  const RfChainParams& cp = a.launch->cp;
  const RfChainRender r = mlt_chain_render(bp);
  const uint64_t* start = a.buffer<uint64_t>(0);
  const int32_t* depth = a.buffer<int32_t>(1);
  for (uint32_t c = b; c < e; ++c)
    mlt_start_chain(a.view, a.camera, r, bp.seed, &cp, c, start[c], depth[c], a.buffer<float>(2), a.buffer<float4>(3),
                    a.buffer<float>(4), a.buffer<uint32_t>(5));
  return false;
}

bool mlt_step(const NativePassArgs& a, uint32_t b, uint32_t e, int) {
  const RfBatchParams& bp = a.launch->bp;
  const RfChainParams& cp = a.launch->cp;
  const RfChainRender r = mlt_chain_render(bp);
  for (uint32_t c = b; c < e; ++c)
    mlt_run_chain(a.view, a.camera, r, bp.seed, &cp, c, a.buffer<float>(0), a.buffer<float>(1), a.buffer<float4>(2),
                  a.buffer<float4>(3), a.buffer<float>(4), a.buffer<int32_t>(5), a.buffer<uint32_t>(6), a.records);
  return false;
}

struct Registry {
  std::mutex mutex;
  std::map<std::string, NativePassFn> passes{{"pt_trace", pt_trace},
                                             {"lt_start_kernel", light_pass<true>},
                                             {"lt_bounce_kernel", light_pass<false>},
                                             {"mlt_bootstrap_kernel", mlt_bootstrap},
                                             {"mlt_start_kernel", mlt_start},
                                             {"mlt_step_kernel", mlt_step}};
};
Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

void* NativeScratch::get(int thread, size_t bytes) {
  Block& b = m_threads[static_cast<size_t>(thread)];
  if (b.bytes < bytes) {
    b.data.reset(static_cast<std::byte*>(::operator new[](bytes, std::align_val_t{kAlign})));
    b.bytes = bytes;
  }
  return b.data.get();
}

NativePassFn find_native_pass(const std::string& kernel) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  auto it = r.passes.find(kernel);
  return it == r.passes.end() ? nullptr : it->second;
}

void register_native_pass(const std::string& kernel, NativePassFn fn) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.passes[kernel] = fn;
}

}  // namespace rf
