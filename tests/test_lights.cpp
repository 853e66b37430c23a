// Light samplers against their densities (chi-square at 1 %, fixed seeds, each with a negative
// control that a wrong density fails): points uniform on a triangle, directions from an
// environment map, directions in a spot light's cone, points on a directional light's disk,
// and the choice of an emitter by power; and textured area emitters' radiance at the sampled
// point.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "chi2.h"
#include "scene/builtin.h"
#include "scene/scene.h"
#include "scene/shapes.h"
#include "shared/rf_bvh.h"
#include "shared/rf_light.h"
#include "test_util.h"

using namespace rf;

namespace {

std::mt19937 g_rng(1);
std::uniform_real_distribution<float> g_u(0.0f, 1.0f);

}  // namespace

// Barycentrics uniform on the triangle: with a = b1 + b2 (density 2a) and t = b1 / a (uniform
// given a), counts over an (a, t) grid follow (a_hi^2 - a_lo^2) / t_bins; the density of a
// sampler uniform in (b1, b2) over the unit square, folded, would not.
TEST(LightSamplers, TrianglePointsAreUniformByArea) {
  const int na = 20, nt = 10, n = 200000;
  std::vector<double> obs(na * nt, 0.0), expect(na * nt, 0.0), wrong(na * nt, 0.0);
  std::mt19937 rng(5);
  for (int i = 0; i < n; ++i) {
    float2 b = sample_triangle_barycentrics(g_u(rng), g_u(rng));
    ASSERT_GE(b.x, 0.0f);
    ASSERT_GE(b.y, 0.0f);
    ASSERT_LE(b.x + b.y, 1.0f + 1e-6f);
    float a = b.x + b.y, t = a > 0 ? b.x / a : 0.5f;
    int ia = std::min(na - 1, static_cast<int>(a * na)), it = std::min(nt - 1, static_cast<int>(t * nt));
    obs[ia * nt + it] += 1;
  }
  for (int ia = 0; ia < na; ++ia)
    for (int it = 0; it < nt; ++it) {
      double a0 = static_cast<double>(ia) / na, a1 = static_cast<double>(ia + 1) / na;
      expect[ia * nt + it] = n * (a1 * a1 - a0 * a0) / nt;
      wrong[ia * nt + it] = static_cast<double>(n) / (na * nt);  // a uniform in [0, 1]
    }
  auto res = test::chi2_counts(obs, expect);
  EXPECT_TRUE(res.passed) << res.message;
  EXPECT_FALSE(test::chi2_counts(obs, wrong).passed);
}

namespace {

// A compiled scene with one environment map: a sky with a small bright sun, so that the
// sampling distribution is far from uniform.
CompiledScene env_scene() {
  Scene s;
  TextureDesc t;
  t.width = 32;
  t.height = 17;
  t.texels.resize(static_cast<size_t>(t.width) * t.height * 3);
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x)
      for (int c = 0; c < 3; ++c) {
        float v = 0.2f + 0.8f * (y < 8 ? 1.0f : 0.1f) + (x == 9 && y == 4 ? 200.0f : 0.0f);
        t.texels[3 * (static_cast<size_t>(y) * t.width + x) + c] = v * (c == 2 ? 1.2f : 1.0f);
      }
  s.textures = {t};
  s.environment.present = true;
  s.environment.texture = 0;
  // a rotation, so that the map's frame is not the world's
  const float a = 0.7f, ca = std::cos(a), sa = std::sin(a);
  const float rot[9] = {ca, 0, sa, 0, 1, 0, -sa, 0, ca};
  std::copy(rot, rot + 9, s.environment.to_local);
  s.materials = {MaterialDesc{}};
  return test::compile_with_one_triangle(s);
}

}  // namespace

// Directions from the environment map follow env_pdf (solid angle), and the density the
// sampler reports is that pdf; a uniform density fails.
TEST(LightSamplers, EnvironmentDirectionsFollowTheirPdf) {
  CompiledScene cs = env_scene();
  ASSERT_EQ(cs.env_light, 0);
  RfLight l = cs.lights[0];
  const float* data = cs.data.data();
  int mismatched = 0;
  auto sampler = [&](float u1, float u2, float3& d) {
    float pdf;
    d = env_sample_dir(data, l, u1, u2, &pdf);
    float check = env_pdf(data, l, d);
    if (std::fabs(pdf - check) > 1e-3f * std::max(pdf, check)) ++mismatched;
    return pdf > 0.0f;
  };
  auto res = test::chi2_test(
      sampler, [&](float3 d) { return env_pdf(data, l, d); }, 400000, 16, 32);
  EXPECT_TRUE(res.passed) << res.message;
  EXPECT_LT(mismatched, 400000 / 1000) << "the density reported with a sample differs from env_pdf";
  auto wrong = test::chi2_test(
      sampler, [](float3) { return 0.25f * RF_INV_PI; }, 400000, 16, 32);
  EXPECT_FALSE(wrong.passed) << wrong.message;
}

// The environment's light samples at the edges of the unit square (a Sobol point can be 0): a
// direction at the map's pole, or past its last cell of mass, has no density; light_sample
// makes it a sample of nothing (radiance 0 at density 1), so that no estimator divides by 0.
// Mitsuba's sensor_thinlens.xml had 2 NaN records in 11 M from these. The control: such
// (u1, u2) do give env_sample_dir a density of 0.
TEST(LightSamplers, EnvironmentSamplesOfNoDensityAreSamplesOfNothing) {
  CompiledScene cs = env_scene();
  RfSceneView sc = host_view(cs);
  const RfLight l = cs.lights[0];
  const float edges[] = {0.0f, 1e-8f, 0.25f, 0.5f, 1.0f - 0x1p-24f, 0.99999994f};
  int degenerate = 0;
  for (float u1 : edges)
    for (float u2 : edges) {
      float pdf = 0;
      env_sample_dir(cs.data.data(), l, u1, u2, &pdf);
      degenerate += !(pdf > 0.0f);
      const RfLightSample ls = light_sample(&sc, 0.5f, u1, u2);
      ASSERT_TRUE(light_is_env(ls.flags));
      EXPECT_TRUE(ls.pdf_area > 0.0f && std::isfinite(ls.pdf_area)) << u1 << " " << u2;
      const float3 w = ls.radiance * (1.0f / ls.pdf_area);  // what every estimator computes
      EXPECT_TRUE(std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z)) << u1 << " " << u2;
    }
  EXPECT_GT(degenerate, 0) << "no (u1, u2) of the edges gave a direction of no density";
}

// A spot light's emission directions are uniform in its cone (light_emission_pdf); a cone of
// another cutoff fails.
TEST(LightSamplers, SpotDirectionsAreUniformInTheCone) {
  RfLightSample ls{};
  float3 axis = normalize(make_float3(0.3f, -0.8f, 0.5f));
  const float cutoff = 35.0f * RF_PI / 180.0f;
  ls.spot_axis = f3_to_f4(axis, std::cos(cutoff));
  ls.flags = light_flags(RF_LIGHT_POINT, -1);
  auto sampler = [&](float u1, float u2, float3& d) {
    d = light_sample_cone(ls, u1, u2);
    return true;
  };
  auto pdf_for = [&](float cos_cut) {
    return [&, cos_cut](float3 d) { return dot(d, axis) >= cos_cut ? 1.0f / (2.0f * RF_PI * (1.0f - cos_cut)) : 0.0f; };
  };
  auto res = test::chi2_test(sampler, pdf_for(std::cos(cutoff)), 300000, 24, 24);
  EXPECT_TRUE(res.passed) << res.message;
  // the density the light paths and the MIS weights use is the same
  float3 inside = light_sample_cone(ls, 0.3f, 0.6f);
  EXPECT_NEAR(light_emission_pdf(ls, light_cos(ls, inside)), 1.0f / (2.0f * RF_PI * (1.0f - std::cos(cutoff))), 1e-4f);
  auto wrong = test::chi2_test(sampler, pdf_for(std::cos(cutoff * 1.15f)), 300000, 24, 24);
  EXPECT_FALSE(wrong.passed) << wrong.message;
}

// The start points of a directional light's (and the environment's) light paths are uniform on
// the disk of the scene's bounding sphere facing the light: counts over rings of equal area are
// equal; counts over rings of equal width are not.
TEST(LightSamplers, DiskPointsAreUniformByArea) {
  const float4 sphere = make_float4(0.5f, -1.0f, 2.0f, 3.0f);
  const float3 dir = normalize(make_float3(0.2f, -1.0f, 0.4f));
  const int rings = 16, sectors = 12, n = 200000;
  std::vector<double> obs(rings * sectors, 0.0), expect(rings * sectors, n / double(rings * sectors)),
      wrong(rings * sectors, 0.0);
  RfFrame f = frame_from_normal(dir);
  std::mt19937 rng(9);
  for (int i = 0; i < n; ++i) {
    float3 p = light_disk_point(sphere, dir, g_u(rng), g_u(rng));
    float3 c = f4_xyz(sphere) - dir * (1.01f * sphere.w);
    float3 q = frame_to_local(f, p - c);
    ASSERT_NEAR(q.z, 0.0f, 1e-4f);  // in the disk's plane
    float r2 = (q.x * q.x + q.y * q.y) / (sphere.w * sphere.w);
    ASSERT_LE(r2, 1.0f + 1e-5f);
    float phi = std::atan2(q.y, q.x) + RF_PI;
    int ri = std::min(rings - 1, static_cast<int>(r2 * rings)),
        si = std::min(sectors - 1, static_cast<int>(phi / (2 * RF_PI) * sectors));
    obs[ri * sectors + si] += 1;
  }
  for (int ri = 0; ri < rings; ++ri)
    for (int si = 0; si < sectors; ++si) {
      double r0 = std::sqrt(static_cast<double>(ri) / rings), r1 = std::sqrt(static_cast<double>(ri + 1) / rings);
      wrong[ri * sectors + si] = n * (r1 - r0) / sectors;  // uniform in the radius
    }
  EXPECT_TRUE(test::chi2_counts(obs, expect).passed) << test::chi2_counts(obs, expect).message;
  EXPECT_FALSE(test::chi2_counts(obs, wrong).passed);
}

// Emitters are chosen in proportion to their power (the probabilities compile_scene gives
// them): counts of light_sample's choices follow pdf_select; a uniform choice fails.
TEST(LightSamplers, EmittersAreChosenByPower) {
  Scene s = builtin_scene("cornell-box");
  PointLightDesc p;
  p.position = {0.3f, 1.2f, 0.2f};
  p.intensity = {2.0f, 1.5f, 1.0f};
  s.point_lights.push_back(p);
  CompiledScene cs = compile_scene(s);
  RfSceneView sc = host_view(cs);
  const int nl = static_cast<int>(cs.lights.size());
  ASSERT_GT(nl, 2);
  const int n = 200000;
  std::vector<double> obs(nl, 0.0), expect(nl, 0.0), wrong(nl, static_cast<double>(n) / nl);
  std::mt19937 rng(11);
  for (int i = 0; i < n; ++i) {
    float u = g_u(rng);
    int li = sample_cdf(&sc.lights[0].cdf, static_cast<int>(sizeof(RfLight) / sizeof(float)), nl, u);
    obs[li] += 1;
  }
  double total = 0;
  for (int i = 0; i < nl; ++i) {
    expect[i] = n * cs.lights[i].pdf_select;
    total += cs.lights[i].pdf_select;
  }
  EXPECT_NEAR(total, 1.0, 1e-5);
  EXPECT_TRUE(test::chi2_counts(obs, expect).passed) << test::chi2_counts(obs, expect).message;
  EXPECT_FALSE(test::chi2_counts(obs, wrong).passed);
}

// A textured area emitter sends the texture's radiance (times `radiance`) from the point that
// light_sample picks and from the point a ray hits, so NEE and hits agree.
TEST(LightSamplers, TexturedAreaEmittersSendTheTexturesRadiance) {
  Scene s;
  TextureDesc t;
  t.type = RF_TEX_CHECKER;
  t.color0 = {4, 0, 0};
  t.color1 = {0, 0, 2};
  s.textures = {t};
  MaterialDesc black;
  black.albedo = {0, 0, 0};
  s.materials = {black};
  Mesh m = shapes::rectangle();  // [-1, 1]^2 at z = 0, facing +z, uv = (p + 1) / 2
  m.emission = {1, 1, 1};
  m.emission_texture = 0;
  s.meshes = {m};
  CompiledScene cs = compile_scene(s);
  RfSceneView sc = host_view(cs);
  ASSERT_EQ(cs.lights.size(), 2u);
  std::mt19937 rng(13);
  for (int i = 0; i < 1000; ++i) {
    RfLightSample ls = light_sample(&sc, g_u(rng), g_u(rng), g_u(rng));
    // the texture at the point: checker of uv = (x + 1) / 2, (y + 1) / 2
    float u = 0.5f * (ls.p.x + 1.0f), v = 0.5f * (ls.p.y + 1.0f);
    bool c0 = (u - std::floor(u) > 0.5f) == (v - std::floor(v) > 0.5f);
    EXPECT_NEAR(ls.radiance.x, c0 ? 4.0f : 0.0f, 1e-5f);
    EXPECT_NEAR(ls.radiance.z, c0 ? 0.0f : 2.0f, 1e-5f);
    // a ray that hits the same point finds the same radiance
    RfHit h = scene_intersect(&sc, ls.p + make_float3(0, 0, 1), make_float3(0, 0, -1));
    ASSERT_GE(h.tri, 0);
    float3 le = light_emitted(&sc, tri_light(cs.tris[h.tri]), h.tri, h.b1, h.b2);
    EXPECT_NEAR(le.x, ls.radiance.x, 1e-4f);
    EXPECT_NEAR(le.z, ls.radiance.z, 1e-4f);
  }
}
