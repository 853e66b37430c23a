// test_native.cpp: the native CPU device against rayfilm's own BVH and against the OpenCL
// device (PoCL in CI): the same queries answer the same, the same renders converge to the
// same images.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "chi2.h"
#include "device/embree_scene.h"
#include "scene/mitsuba_xml.h"
#include "shared/rf_bvh.h"
#include "test_util.h"
#include "util/parallel_radix.h"
#include "util/work_queue.h"

namespace rf {
namespace {

const std::string kScenes = std::string(RF_SOURCE_DIR) + "/tests/scenes/";

Scene scene_named(const std::string& name) {
  if (name.find('/') == std::string::npos && name.rfind("cornell", 0) == 0) return builtin_scene(name);
  return load_mitsuba_xml(kScenes + name + ".xml");
}

// The box around a compiled scene's vertices.
void scene_bounds(const CompiledScene& cs, float lo[3], float hi[3]) {
  for (int k = 0; k < 3; ++k) lo[k] = INFINITY, hi[k] = -INFINITY;
  for (size_t i = 0; i < cs.positions.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], cs.positions[i]);
    hi[i % 3] = std::max(hi[i % 3], cs.positions[i]);
  }
}

// Random rays through the scene's bounds (origins in the box grown by a fifth, directions
// uniform on the sphere): Embree's closest hits name rayfilm's triangle at rayfilm's distance,
// its occlusion answers agree on both sides of the hit, and hidden emitters are passed through
// alike. Ties (a ray through an edge or a vertex shared by two triangles) may name either
// triangle at the same distance; they are counted and bounded.
TEST(Native, EmbreeHitsMatchTheBvh) {
  for (const char* name : {"cornell-box", "cornell-teapot", "cornell-glass", "meshes", "teapot", "textured",
                           "real/studio", "envlit"}) {
    SCOPED_TRACE(name);
    const CompiledScene cs = compile_scene(scene_named(name));
    EmbreeScene embree(cs);
    RfSceneView own = host_view(cs), fast = own;
    ASSERT_EQ(own.engine, nullptr);
    fast.engine = embree.engine();

    float lo[3], hi[3];
    scene_bounds(cs, lo, hi);
    std::mt19937 rng(20261216);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const int kRays = 20000;
    int hits = 0, ties = 0, emitter_hits = 0;
    for (int r = 0; r < kRays; ++r) {
      float3 o;
      float* oc = &o.x;
      for (int k = 0; k < 3; ++k) oc[k] = lo[k] + (hi[k] - lo[k]) * (1.2f * u(rng) - 0.1f);
      const float z = 1 - 2 * u(rng), phi = 6.2831853f * u(rng), s = std::sqrt(std::max(0.0f, 1 - z * z));
      const float3 d = {s * std::cos(phi), s * std::sin(phi), z};
      for (int skip = 0; skip < 2; ++skip) {
        const RfHit a = bvh_traverse(&own, o, d, 0.0f, RF_INF, 0, skip);
        const RfHit b = bvh_traverse(&fast, o, d, 0.0f, RF_INF, 0, skip);
        ASSERT_EQ(a.tri >= 0, b.tri >= 0) << "ray " << r << " skip " << skip << ": t " << a.t << " vs " << b.t;
        if (a.tri < 0) continue;
        const float tol = 1e-4f * std::max(1.0f, a.t);
        ASSERT_NEAR(a.t, b.t, tol) << "ray " << r;
        if (a.tri != b.tri) {
          // a tie: Embree's triangle must pass through the same point (a shared edge, or
          // coplanar overlapping surfaces such as a light on a ceiling)
          ++ties;
          const float* v = &cs.positions[9 * static_cast<size_t>(b.tri)];
          const float3 p0 = {v[0], v[1], v[2]}, p1 = {v[3], v[4], v[5]}, p2 = {v[6], v[7], v[8]};
          const float3 x = o + d * b.t, e1 = p1 - p0, e2 = p2 - p0, n = cross(e1, e2);
          const float nn = dot(n, n);
          ASSERT_LT(std::fabs(dot(x - p0, n)) / std::sqrt(nn), tol) << "ray " << r << ": Embree's triangle is elsewhere";
          const float b1 = dot(cross(x - p0, e2), n) / nn, b2 = dot(cross(e1, x - p0), n) / nn;
          for (float w : {b1, b2, 1.0f - b1 - b2}) ASSERT_GE(w, -1e-3f) << "ray " << r << ": outside Embree's triangle";
        } else {
          EXPECT_NEAR(a.b1, b.b1, 1e-3f) << "ray " << r;
          EXPECT_NEAR(a.b2, b.b2, 1e-3f) << "ray " << r;
        }
        if (skip) {
          ASSERT_LT(tri_light(cs.tris[static_cast<size_t>(b.tri)]), 0) << "a hidden emitter was hit";
        } else {
          ++hits;
          emitter_hits += tri_light(cs.tris[static_cast<size_t>(b.tri)]) >= 0;
        }
        // occlusion: nothing strictly before the hit, something up to just past it
        if (a.t > 1e-2f && !skip) {
          EXPECT_EQ(bvh_traverse(&fast, o, d, 0.0f, 0.99f * a.t, 1, 0).tri >= 0,
                    bvh_traverse(&own, o, d, 0.0f, 0.99f * a.t, 1, 0).tri >= 0)
              << "ray " << r;
          EXPECT_GE(bvh_traverse(&fast, o, d, 0.0f, 1.01f * a.t, 1, 0).tri, 0) << "ray " << r;
        }
        // clip planes: a tmin past the first hit finds what the BVH finds beyond it
        const RfHit ca = bvh_traverse(&own, o, d, 1.001f * a.t, RF_INF, 0, skip);
        const RfHit cb = bvh_traverse(&fast, o, d, 1.001f * a.t, RF_INF, 0, skip);
        ASSERT_EQ(ca.tri >= 0, cb.tri >= 0) << "ray " << r << " beyond the first hit";
        if (ca.tri >= 0) {
          ASSERT_NEAR(ca.t, cb.t, 1e-4f * std::max(1.0f, ca.t));
        }
      }
    }
    EXPECT_GT(hits, kRays / 10) << "the rays must mostly meet the scene for the test to mean anything";
    RecordProperty(std::string("embree_ties_") + name, ties);
    if (std::string(name).rfind("cornell", 0) == 0) {
      EXPECT_GT(emitter_hits, 0) << "the light must be hit sometimes";
    }
  }
}

// EmbreeScene::query, the packets of the native device's camera-path wavefront, answers as
// the one-ray queries do, ray by ray: the same triangle at the same distance (Embree's packet
// and single-ray kernels run the same test, so exactly), for closest hits and occlusion,
// emitters hidden or not (by ray masks, and by the context filter an Embree without masks
// needs), segments clipped at both ends, and a count that leaves a partial packet (idle lanes
// must not write).
TEST(Native, PacketQueriesMatchSingleRays) {
  for (int by_masks = 0; by_masks < 2; ++by_masks)
    for (const char* name : {"cornell-box", "cornell-glass", "real/studio", "envlit"}) {
      SCOPED_TRACE(std::string(name) + (by_masks ? ", emitters skipped by ray masks" : ", by the context filter"));
      const CompiledScene cs = compile_scene(scene_named(name));
      EmbreeScene embree(cs, by_masks != 0);
      if (by_masks) ASSERT_TRUE(embree.skips_by_masks()) << "Debian's Embree 3.13 has ray masks; this one has not";
      ASSERT_EQ(embree.skips_by_masks(), by_masks != 0);
      RfSceneView fast = host_view(cs);
      fast.engine = embree.engine();
      float lo[3], hi[3];
      scene_bounds(cs, lo, hi);
      std::mt19937 rng(20261224);
      std::uniform_real_distribution<float> u(0.0f, 1.0f);
      const size_t kRays = 1003;
      std::vector<float3> o(kRays), d(kRays);
      std::vector<float> tmin(kRays), tmax(kRays);
      const float extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
      for (size_t r = 0; r < kRays; ++r) {
        float* oc = &o[r].x;
        for (int k = 0; k < 3; ++k) oc[k] = lo[k] + (hi[k] - lo[k]) * (1.2f * u(rng) - 0.1f);
        const float z = 1 - 2 * u(rng), phi = 6.2831853f * u(rng), s = std::sqrt(std::max(0.0f, 1 - z * z));
        d[r] = {s * std::cos(phi), s * std::sin(phi), z};
        tmin[r] = r % 3 == 0 ? 0.1f * extent * u(rng) : 0.0f;
        tmax[r] = r % 2 == 0 ? extent * u(rng) : RF_INF;
      }
      int hits = 0;
      for (int any = 0; any < 2; ++any)
        for (int skip = 0; skip < 2; ++skip) {
          std::vector<RfHit> packed(kRays + 1);
          packed[kRays].tri = -7;  // past the count: must stay untouched
          embree.query(kRays, o.data(), d.data(), tmin.data(), tmax.data(), any != 0, skip != 0, packed.data());
          EXPECT_EQ(packed[kRays].tri, -7) << "a query wrote past its count";
          for (size_t r = 0; r < kRays; ++r) {
            const RfHit one = bvh_traverse(&fast, o[r], d[r], tmin[r], tmax[r], any, skip);
            ASSERT_EQ(packed[r].tri >= 0, one.tri >= 0) << "ray " << r << " any " << any << " skip " << skip;
            if (one.tri < 0 || any) continue;
            if (skip) ASSERT_LT(tri_light(cs.tris[static_cast<size_t>(one.tri)]), 0) << "a hidden emitter was hit";
            ++hits;
            ASSERT_EQ(packed[r].tri, one.tri) << "ray " << r;
            ASSERT_EQ(packed[r].t, one.t) << "ray " << r;
            ASSERT_EQ(packed[r].b1, one.b1) << "ray " << r;
            ASSERT_EQ(packed[r].b2, one.b2) << "ray " << r;
          }
        }
      EXPECT_GT(hits, static_cast<int>(kRays / 10))
          << "the rays must mostly meet the scene for the test to mean anything";
    }
}

// compile_scene(own_bvh = false), what the CLI compiles for the native device: one leaf over
// the triangles in input order. Its traversal still answers as Embree does, and a native
// render of it is the render of the fully built scene (same samples; only the triangle
// order, so float ties, differ).
TEST(Native, SceneWithoutOwnBvhRendersTheSame) {
  const Scene scene = builtin_scene("cornell-teapot");
  const CompiledScene flat = compile_scene(scene, false), full = compile_scene(scene);
  ASSERT_EQ(flat.nodes.size(), 1u);
  ASSERT_EQ(flat.tris.size(), full.tris.size());
  EmbreeScene embree(flat);
  RfSceneView own = host_view(flat), fast = own;
  fast.engine = embree.engine();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int r = 0; r < 2000; ++r) {
    const float3 o = {0.8f * u(rng), 1.0f + 0.8f * u(rng), 0.8f * u(rng)};
    const float3 d = f3_normalize(float3{u(rng), u(rng), u(rng)});
    const RfHit a = bvh_traverse(&own, o, d, 0.0f, RF_INF, 0, 0), b = bvh_traverse(&fast, o, d, 0.0f, RF_INF, 0, 0);
    ASSERT_EQ(a.tri >= 0, b.tri >= 0) << "ray " << r;
    if (a.tri >= 0) {
      ASSERT_NEAR(a.t, b.t, 1e-4f * std::max(1.0f, a.t)) << "ray " << r;
    }
  }
  const int w = 48, h = 48;
  RenderSettings rs;
  rs.samples = static_cast<uint64_t>(w) * h * 16;
  rs.quiet = true;
  const RfCamera cam = make_camera(scene.camera, w, h, scene.filter);
  MemoryFilm a(w, h), b(w, h);
  render(test::backend(test::On::Native), flat, cam, rs, a);
  render(test::backend(test::On::Native), full, cam, rs, b);
  int same = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float3 p = a.value(x, y), q = b.value(x, y);
      same += std::fabs((p.x + p.y + p.z) - (q.x + q.y + q.z)) <= 1e-3f * std::max(std::fabs(p.x + p.y + p.z), 1e-3f);
    }
  EXPECT_GE(same, w * h * 9 / 10) << same << " of " << w * h << " pixels equal";
  EXPECT_GT(test::mean_value(a), 0.01);
}

// Per-block means of an image, channel-averaged: the unit the agreement tests compare.
std::vector<double> blocks_of(const MemoryFilm& f, int block) {
  const int bx = f.width() / block, by = f.height() / block;
  std::vector<double> b(static_cast<size_t>(bx) * by, 0.0);
  for (int y = 0; y < by * block; ++y)
    for (int x = 0; x < bx * block; ++x) {
      float3 v = f.value(x, y);
      b[static_cast<size_t>(y / block) * bx + x / block] += (v.x + v.y + v.z) / 3.0 / (block * block);
    }
  return b;
}

struct AgreeCase {
  const char* scene;
  std::vector<const char*> integrators;
};
void PrintTo(const AgreeCase& c, std::ostream* os) { *os << c.scene; }
class NativeAgreement : public ::testing::TestWithParam<AgreeCase> {};

// The native device's images against PoCL's for the same scene, integrator and sample count,
// four seeds on each device (independent seeds, so the test is the parity tests' two-sample
// chi-square on 8x8 blocks: the block variance is estimated from the spread of the runs, plus
// a 1 % relative floor; bound: twice the 0.001 quantile). Then the same seed on both devices:
// the same sample sequence through the same physics gives the same image, up to the rare path
// that float differences between the compilers and ray engines send elsewhere.
TEST_P(NativeAgreement, MatchesOpenCL) {
  const AgreeCase& c = GetParam();
  const Scene scene = scene_named(c.scene);
  const bool builtin = std::string(c.scene).rfind("cornell", 0) == 0;
  const int w = builtin ? 64 : scene.default_width, h = builtin ? 64 : scene.default_height;
  const int kBlock = 8, kSeeds = 4, kSpp = 64 / test::kSanitizedSppDivisor;
  for (const char* integ : c.integrators) {
    SCOPED_TRACE(integ);
    RenderSettings rs;
    rs.integrator = &integrator_named(integ);
    rs.samples = static_cast<uint64_t>(w) * h * kSpp;
    if (!builtin) {
      rs.max_depth = scene.hints.max_depth;
      rs.rr_depth = scene.hints.rr_depth;
      rs.hide_emitters = scene.hints.hide_emitters;
    }
    std::vector<std::vector<double>> runs[2];
    std::unique_ptr<MemoryFilm> first[2];
    for (int dev = 0; dev < 2; ++dev)
      for (int s = 0; s < kSeeds; ++s) {
        rs.seed = 100 + 10 * dev + s;
        auto r = test::render_scene(scene, w, h, rs, dev == 0 ? test::On::OpenCL : test::On::Native);
        runs[dev].push_back(blocks_of(*r.film, kBlock));
        if (s == 0 && dev == 1) first[1] = std::move(r.film);
      }
    const size_t nb = runs[0][0].size();
    double stat = 0;
    for (size_t k = 0; k < nb; ++k) {
      double m[2] = {0, 0}, v[2] = {0, 0};
      for (int dev = 0; dev < 2; ++dev) {
        for (auto& r : runs[dev]) m[dev] += r[k] / kSeeds;
        for (auto& r : runs[dev]) v[dev] += (r[k] - m[dev]) * (r[k] - m[dev]) / (kSeeds - 1);
      }
      const double d = m[0] - m[1], ref = 0.5 * (m[0] + m[1]);
      stat += d * d / ((v[0] + v[1]) / kSeeds + 1e-4 * ref * ref + 1e-12);
    }
    RecordProperty(std::string("native_chi2_") + c.scene + "_" + integ, std::to_string(stat));
    EXPECT_LT(stat, 2.0 * test::chi2_quantile(0.001, static_cast<int>(nb))) << c.scene << " " << integ;

    // Same seed (the native device's first run, seed 110) on PoCL: most pixels equal.
    rs.seed = 110;
    auto cl = test::render_scene(scene, w, h, rs, test::On::OpenCL);
    int same = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float3 a = cl.film->value(x, y), b = first[1]->value(x, y);
        const float ma = (a.x + a.y + a.z) / 3, mb = (b.x + b.y + b.z) / 3;
        same += std::fabs(ma - mb) <= 1e-3f * std::max(std::fabs(ma), 1e-3f);
      }
    EXPECT_GE(same, w * h * 9 / 10) << "same seed, same samples: " << same << " of " << w * h << " pixels equal";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Devices, NativeAgreement,
    ::testing::Values(AgreeCase{"cornell-box", {"pt", "lt", "ibpt"}}, AgreeCase{"cornell-glass", {"pt", "lt", "ibpt"}},
                      AgreeCase{"meshes", {"pt", "lt", "ibpt"}}, AgreeCase{"textured", {"pt", "lt", "ibpt"}},
                      AgreeCase{"envlit", {"pt", "lt", "ibpt"}}, AgreeCase{"principled", {"pt", "lt", "ibpt"}},
                      AgreeCase{"bumped", {"pt", "lt", "ibpt"}}, AgreeCase{"blended", {"pt", "lt", "ibpt"}},
                      AgreeCase{"thin", {"pt", "lt", "ibpt"}}, AgreeCase{"real/clipped", {"pt", "lt", "ibpt"}}),
    [](const ::testing::TestParamInfo<AgreeCase>& i) {
      std::string n = i.param.scene;
      for (char& ch : n)
        if (ch == '/' || ch == '-') ch = '_';
      return n;
    });

// The native device's Morton sort over its workers: the pairs in the order std::stable_sort
// gives them (sorted by the low key_bits bits, equal keys in input order), for counts that
// leave empty and partial parts, keys with many and with no duplicates, every digit split
// (key bits below, at and above the 8-bit top digit, up to 32), run step by step and through
// a WorkQueue of three threads.
TEST(Native, ParallelRadixSortIsTheStableSort) {
  std::mt19937 rng(20261224);
  WorkQueue queue(3);
  ParallelRadixSort sorter;
  for (uint32_t n : {0u, 1u, 5u, 17u, 1000u, 65536u, 100003u})
    for (int key_bits : {1, 2, 7, 8, 9, 14, 17, 18, 24, 25, 32})
      for (int dup = 0; dup < 2; ++dup)
        for (int queued = 0; queued < 2; ++queued) {
          SCOPED_TRACE("n " + std::to_string(n) + ", key bits " + std::to_string(key_bits) +
                       (dup ? ", few distinct keys" : "") + (queued ? ", queued" : ", step by step"));
          const uint32_t mask = key_bits == 32 ? 0xFFFFFFFFu : (1u << key_bits) - 1u;
          std::vector<uint32_t> keys(n), vals(n);
          for (uint32_t i = 0; i < n; ++i) {
            keys[i] = dup ? (rng() % 7u) * (mask / 7u + 1u) & mask : rng() & mask;
            vals[i] = i * 2654435761u;  // values unrelated to their order
          }
          sorter.reserve(n + 3);  // more room than pairs
          std::copy(keys.begin(), keys.end(), sorter.keys());
          std::copy(vals.begin(), vals.end(), sorter.vals());
          const ParallelRadixSort::Plan plan = ParallelRadixSort::plan(n, key_bits);
          const uint32_t* sorted = nullptr;
          if (queued) {
            sorted = sorter.sort(n, key_bits, [&](uint32_t count, uint32_t grain, auto body) {
              queue.submit(count, grain, [body](uint32_t b, uint32_t e, int) { body(b, e); });
            });
            queue.wait_all();
          } else {
            for (uint32_t p = 0; p < plan.parts; ++p) sorter.count_part(plan, p);
            for (uint32_t p = plan.parts; p-- > 0;) sorter.scatter_part(plan, p);  // any order
            if (plan.passes > 0)
              for (uint32_t q = 0; q < ParallelRadixSort::kBuckets; ++q) sorter.sort_bucket(plan, q);
            sorted = sorter.sorted_vals(plan);
          }
          std::vector<uint32_t> order(n);
          for (uint32_t i = 0; i < n; ++i) order[i] = i;
          std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
          for (uint32_t i = 0; i < n; ++i) {
            ASSERT_EQ(sorted[i], vals[order[i]]) << "position " << i;
            ASSERT_EQ(sorter.sorted_keys(plan)[i], keys[order[i]]) << "position " << i;
          }
        }
}

// As the native device queues them: batch after batch of (keys, sort, read) jobs, each batch's
// jobs queued before the one before it has run, the last batch shorter. Each batch reads its
// own order (a sort queued later must not change what an earlier one's jobs do).
TEST(Native, ParallelRadixSortsQueuedAheadKeepTheirOwnBatch) {
  WorkQueue queue(2);
  ParallelRadixSort sorter;
  const uint32_t kBatch = 40000;
  const int kKeyBits = 18;
  sorter.reserve(kBatch);
  const std::vector<uint32_t> sizes = {kBatch, kBatch, kBatch, 12345, 7};
  std::vector<std::vector<uint32_t>> got(sizes.size());
  auto key_of = [](size_t batch, uint32_t j) { return (static_cast<uint32_t>(batch) * 7919u + j * 2654435761u) >> 14; };
  for (size_t k = 0; k < sizes.size(); ++k) {
    const uint32_t n = sizes[k];
    queue.submit(n, 256, [&sorter, &key_of, k](uint32_t b, uint32_t e, int) {
      for (uint32_t j = b; j < e; ++j) sorter.keys()[j] = key_of(k, j), sorter.vals()[j] = j;
    });
    const uint32_t* order = sorter.sort(n, kKeyBits, [&](uint32_t count, uint32_t grain, auto body) {
      queue.submit(count, grain, [body](uint32_t b, uint32_t e, int) { body(b, e); });
    });
    queue.submit(1, 1, [&got, order, n, k](uint32_t, uint32_t, int) { got[k].assign(order, order + n); });
  }
  queue.wait_all();
  for (size_t k = 0; k < sizes.size(); ++k) {
    SCOPED_TRACE("batch " + std::to_string(k));
    std::vector<uint32_t> want(sizes[k]);
    for (uint32_t j = 0; j < sizes[k]; ++j) want[j] = j;
    std::stable_sort(want.begin(), want.end(), [&](uint32_t a, uint32_t b) { return key_of(k, a) < key_of(k, b); });
    ASSERT_EQ(got[k], want);
  }
}

}  // namespace
}  // namespace rf
