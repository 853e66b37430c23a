// ray_bench: what Embree's packet queries would buy the native device (docs/devices.md,
// "Where the time goes"). The same rays traced one at a time through rf_engine_query (what the
// native device does) and as 8-wide packets (rtcIntersect8 / rtcOccluded8), for five kinds of
// rays of a path tracer in Morton order: camera rays, shadow rays from the first hits to the
// light, uniformly random bounce rays from the first hits, and from those rays' hits (second
// vertices, spread over the scene) shadow rays and random bounce rays again. RAY_BENCH_SCENE
// names a scene file to use instead of the built-in teapot Cornell box.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "device/embree_scene.h"
#include "scene/builtin.h"
#include "scene/scene.h"
#include "scene/scene_file.h"
#include "shared/rf_bvh.h"
#include "shared/rf_camera.h"
#include "shared/rf_morton.h"

namespace {

struct Rays {
  std::vector<float3> o, d;
  std::vector<float> tmax;
};

struct Setup {
  rf::CompiledScene cs;
  std::unique_ptr<rf::EmbreeScene> embree;
  RfSceneView view{};
  Rays camera, shadow, bounce, shadow2, bounce2;
};

Setup& setup() {
  static Setup s = [] {
    Setup st;
    const char* file = std::getenv("RAY_BENCH_SCENE");
    rf::Scene scene = file && *file ? rf::load_scene_file(file, {}) : rf::builtin_scene("cornell-teapot");
    st.cs = rf::compile_scene(scene, false);
    st.embree = std::make_unique<rf::EmbreeScene>(st.cs);
    st.view = rf::host_view(st.cs);
    st.view.engine = st.embree->engine();
    const int w = 256, h = 256;
    RfCamera cam = rf::make_camera(scene.camera, w, h);
    std::vector<std::pair<uint32_t, uint32_t>> px;  // Morton order of the pixels
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x) px.push_back({morton_encode(x, y), y * w + x});
    std::sort(px.begin(), px.end());
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    float3 light = {0, 0, 0};  // the centroid of the emitting triangles' vertices
    int nl = 0;
    for (size_t t = 0; t < st.cs.tris.size(); ++t)
      if (tri_light(st.cs.tris[t]) >= 0)
        for (int k = 0; k < 3; ++k, ++nl)
          light = light + float3{st.cs.positions[9 * t + 3 * k], st.cs.positions[9 * t + 3 * k + 1],
                                 st.cs.positions[9 * t + 3 * k + 2]};
    light = light * (1.0f / std::max(nl, 1));
    for (auto [key, i] : px) {
      const float fx = (i % w + u(rng)) / w, fy = (i / w + u(rng)) / h;
      float3 lens = camera_lens_point(&cam, 0.5f, 0.5f);
      float3 d = camera_ray_direction(&cam, fx * w, fy * h, lens);
      st.camera.o.push_back(lens), st.camera.d.push_back(d), st.camera.tmax.push_back(RF_INF);
      RfHit hit = bvh_traverse(&st.view, lens, d, 0.0f, RF_INF, 0, 0);
      if (hit.tri < 0) continue;
      float3 p = lens + d * (0.999f * hit.t);
      auto add_shadow_ray = [&light](Rays& r, float3 from) {  // from `from` to just short of the light
        float3 to = light - from;
        float len = std::sqrt(dot(to, to));
        r.o.push_back(from), r.d.push_back(to * (1.0f / len)), r.tmax.push_back(0.999f * len);
      };
      add_shadow_ray(st.shadow, p);
      auto random_dir = [&] {
        float z = 1 - 2 * u(rng), phi = 6.2831853f * u(rng), r = std::sqrt(std::max(0.0f, 1 - z * z));
        return float3{r * std::cos(phi), r * std::sin(phi), z};
      };
      const float3 bd = random_dir();
      st.bounce.o.push_back(p), st.bounce.d.push_back(bd), st.bounce.tmax.push_back(RF_INF);
      RfHit h2 = bvh_traverse(&st.view, p, bd, 0.0f, RF_INF, 0, 0);
      if (h2.tri < 0) continue;
      float3 p2 = p + bd * (0.999f * h2.t);
      add_shadow_ray(st.shadow2, p2);
      st.bounce2.o.push_back(p2), st.bounce2.d.push_back(random_dir()), st.bounce2.tmax.push_back(RF_INF);
    }
    return st;
  }();
  return s;
}

const Rays& rays_of(int kind) {
  Setup& s = setup();
  const Rays* all[] = {&s.camera, &s.shadow, &s.bounce, &s.shadow2, &s.bounce2};
  return *all[kind];
}
const char* kind_name(int kind) {
  const char* names[] = {"camera", "shadow", "bounce", "shadow, second vertices", "bounce, second vertices"};
  return names[kind];
}
bool is_shadow(int kind) { return kind == 1 || kind == 3; }

void BM_Single(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  const Rays& r = rays_of(kind);
  const RfSceneView& v = setup().view;
  const int any = is_shadow(kind);
  for (auto _ : state) {
    int hits = 0;
    for (size_t i = 0; i < r.o.size(); ++i) hits += bvh_traverse(&v, r.o[i], r.d[i], 0.0f, r.tmax[i], any, 0).tri >= 0;
    benchmark::DoNotOptimize(hits);
  }
  state.SetLabel(kind_name(kind));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * r.o.size()));
}

// The rays as 8-wide packets of consecutive rays; returns the hits (or blocked segments).
int trace_packets(const Rays& r, bool shadow, RTCScene scene) {
  int hits = 0;
  for (size_t i = 0; i < r.o.size(); i += 8) {
    alignas(32) int valid[8];
    alignas(32) RTCRayHit8 rh;
    for (int k = 0; k < 8; ++k) {
      const size_t j = std::min(i + k, r.o.size() - 1);
      valid[k] = i + k < r.o.size() ? -1 : 0;
      rh.ray.org_x[k] = r.o[j].x, rh.ray.org_y[k] = r.o[j].y, rh.ray.org_z[k] = r.o[j].z;
      rh.ray.dir_x[k] = r.d[j].x, rh.ray.dir_y[k] = r.d[j].y, rh.ray.dir_z[k] = r.d[j].z;
      rh.ray.tnear[k] = 0.0f, rh.ray.tfar[k] = r.tmax[j], rh.ray.time[k] = 0.0f;
      rh.ray.mask[k] = 0xFFFFFFFFu, rh.ray.id[k] = 0, rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    }
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    if (shadow) {
      rtcOccluded8(valid, scene, &ctx, &rh.ray);
      for (int k = 0; k < 8; ++k) hits += valid[k] && rh.ray.tfar[k] < 0.0f;
    } else {
      rtcIntersect8(valid, scene, &ctx, &rh);
      for (int k = 0; k < 8; ++k) hits += valid[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
    }
  }
  return hits;
}

void BM_Packet8(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  const Rays& r = rays_of(kind);
  RTCScene scene = setup().embree->rtc_scene();
  for (auto _ : state) benchmark::DoNotOptimize(trace_packets(r, is_shadow(kind), scene));
  state.SetLabel(kind_name(kind));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * r.o.size()));
}

// The same packets, each group of 256 consecutive rays (a wavefront's) ordered by direction
// octant first, so that a packet's rays share their signs. (Measured: 1.4x for second-vertex
// shadow rays here, but 2-3 % slower in the native device's renders, whose rays are already
// in Morton order of their camera samples; not used there.)
void BM_Packet8Octant(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  const Rays& src = rays_of(kind);
  Rays r = src;
  for (size_t g = 0; g < r.o.size(); g += 256) {
    const size_t e = std::min(r.o.size(), g + 256);
    std::vector<size_t> idx;
    for (size_t i = g; i < e; ++i) idx.push_back(i);
    auto oct = [&](size_t i) { return (src.d[i].x < 0) | (src.d[i].y < 0) << 1 | (src.d[i].z < 0) << 2; };
    std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return oct(a) < oct(b); });
    for (size_t k = 0; k < idx.size(); ++k)
      r.o[g + k] = src.o[idx[k]], r.d[g + k] = src.d[idx[k]], r.tmax[g + k] = src.tmax[idx[k]];
  }
  RTCScene scene = setup().embree->rtc_scene();
  for (auto _ : state) benchmark::DoNotOptimize(trace_packets(r, is_shadow(kind), scene));
  state.SetLabel(kind_name(kind));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * r.o.size()));
}

}  // namespace

BENCHMARK(BM_Single)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Packet8Octant)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Packet8)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
