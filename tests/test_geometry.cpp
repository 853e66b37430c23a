// BVH construction and traversal against brute force; the built-in scenes' geometry.
#include <gtest/gtest.h>

#include <random>

#include "scene/builtin.h"
#include "scene/bvh.h"
#include "scene/scene.h"
#include "shared/rf_bvh.h"
#include "shared/rf_pt.h"

namespace {

rf::Scene random_soup(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(-1.0f, 1.0f), S(-0.15f, 0.15f);
  rf::Scene s;
  s.name = "soup";
  s.materials = {rf::MaterialDesc{}};
  rf::Mesh m;
  for (int i = 0; i < n; ++i) {
    float3 c{U(rng), U(rng), U(rng)};
    for (int k = 0; k < 3; ++k) m.positions.push_back({c.x + S(rng), c.y + S(rng), c.z + S(rng)});
    m.indices.insert(m.indices.end(), {uint32_t(3 * i), uint32_t(3 * i + 1), uint32_t(3 * i + 2)});
  }
  s.meshes = {m};
  return s;
}

}  // namespace

TEST(Bvh, ClosestHitEqualsBruteForceOnRandomSoup) {
  for (unsigned seed : {1u, 2u, 3u}) {
    rf::CompiledScene cs = rf::compile_scene(random_soup(2000, seed));
    RfSceneView sc = rf::host_view(cs);
    std::mt19937 rng(seed + 100);
    std::uniform_real_distribution<float> U(-1.5f, 1.5f);
    int hits = 0;
    for (int r = 0; r < 3000; ++r) {
      float3 o = make_float3(U(rng), U(rng), U(rng));
      float3 d = f3_normalize(make_float3(U(rng), U(rng), U(rng)));
      RfHit h = scene_intersect(&sc, o, d);
      float best = RF_INF;
      int best_tri = -1;
      for (size_t t = 0; t < cs.tris.size(); ++t) {
        float b1, b2;
        float tt = intersect_triangle(cs.tris[t], o, d, 0.0f, best, &b1, &b2);
        if (tt > 0.0f) best = tt, best_tri = static_cast<int>(t);
      }
      ASSERT_EQ(h.tri, best_tri) << "ray " << r;
      if (best_tri >= 0) {
        ++hits;
        ASSERT_FLOAT_EQ(h.t, best);
        // occlusion agrees: blocked before the hit, free just short of it when nothing is nearer
        EXPECT_TRUE(scene_occluded(&sc, o, d, best * 1.001f));
      } else {
        EXPECT_FALSE(scene_occluded(&sc, o, d, RF_INF));
      }
    }
    EXPECT_GT(hits, 500);  // the test exercises hits, not only misses
  }
}

TEST(Bvh, TreeIsWithinTraversalStackAndCoversAllTriangles) {
  rf::CompiledScene cs = rf::compile_scene(random_soup(20000, 9));
  EXPECT_LT(cs.bvh_depth, RF_BVH_STACK);
  std::vector<int> seen(cs.tris.size(), 0);
  for (const RfBvhNode& n : cs.nodes)
    if (n.count > 0)
      for (int i = n.offset; i < n.offset + n.count; ++i) seen[i]++;
  for (int s : seen) ASSERT_EQ(s, 1);
}

TEST(Scene, CornellBoxLightFacesDownAndFurnaceFacesInward) {
  rf::CompiledScene cb = rf::compile_scene(rf::builtin_scene("cornell-box"));
  ASSERT_EQ(cb.lights.size(), 2u);
  for (const RfLight& l : cb.lights) EXPECT_LT(tri_geometric_normal(cb.tris[l.tri]).y, -0.99f);
  EXPECT_FLOAT_EQ(cb.lights.back().cdf, 1.0f);
  rf::CompiledScene f = rf::compile_scene(rf::furnace_scene(0.5f, 1.0f));
  EXPECT_EQ(f.lights.size(), f.tris.size());
  for (const RfTriangle& t : f.tris) {
    float3 c = f4_xyz(t.v0) + (f4_xyz(t.e1) + f4_xyz(t.e2)) * (1.0f / 3.0f);
    EXPECT_LT(dot(tri_geometric_normal(t), c), 0.0f);  // normal points toward the centre
  }
}

TEST(Scene, TeapotStaysInsideItsControlHull) {
  rf::Mesh t = rf::tessellate_teapot(8);
  EXPECT_EQ(t.positions.size(), t.normals.size());
  EXPECT_EQ(t.indices.size(), 32u * 8 * 8 * 6);
  // Bezier control hull bounds: |x| <= 3.525, |y| <= 2, 0 <= z <= 3.15.
  for (const float3& p : t.positions) {
    EXPECT_LE(std::fabs(p.x), 3.53f);
    EXPECT_LE(std::fabs(p.y), 2.01f);
    EXPECT_GE(p.z, -0.01f);
    EXPECT_LE(p.z, 3.16f);
  }
}

TEST(Scene, RejectsUnusableScenes) {
  rf::Scene s;
  s.name = "empty";
  s.materials = {{}};
  EXPECT_THROW(rf::compile_scene(s), std::invalid_argument);
  rf::Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 5};
  s.meshes = {m};
  EXPECT_THROW(rf::compile_scene(s), std::invalid_argument);
}
