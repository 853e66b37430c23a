// BSDFs: for every material, the chi-square fit of its sampler to its pdf at several incident
// directions, weight = eval / pdf, reciprocity (radiance BSDF against the importance adjoint),
// energy (albedo at most 1); then closed-form checks of Fresnel, Snell and the limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "chi2.h"
#include "scene/mitsuba_xml.h"
#include "scene/scene.h"
#include "shared/rf_bsdf.h"
#include "shared/rf_bump.h"
#include "shared/rf_pt.h"
#include "test_util.h"

namespace {

float3 dir_from(float theta, float phi) {
  return make_float3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
}

// A material compiled as a scene compiles it (plastics get their tables in `data`).
struct Compiled {
  RfMaterial m;
  std::vector<float> data;
};

Compiled compile(const rf::MaterialDesc& md) {
  rf::Scene s;
  s.materials = {md};
  rf::CompiledScene cs = rf::test::compile_with_one_triangle(s);
  return Compiled{cs.materials[0], cs.data};
}

struct Case {
  std::string name;
  rf::MaterialDesc md;
  bool transmits;  // incident directions from below too
  // false: Mitsuba's model transmits reciprocally only where its facet masks let both
  // directions through (principledthin's specular transmission, docs/materials.md T.2); its
  // importance mode is the adjoint instead, which the test below still asserts
  bool reciprocal = true;
};

rf::MaterialDesc desc(int type, float au = 0.1f, float av = 0.1f, int dist = RF_DIST_GGX) {
  rf::MaterialDesc md;
  md.type = type;
  md.albedo = {0.8f, 0.6f, 0.4f};
  md.ior = 1.5f;
  md.alpha_u = au;
  md.alpha_v = av;
  md.distribution = dist;
  md.eta = {0.2f, 0.9f, 1.1f};
  md.k = {3.0f, 2.5f, 2.0f};
  md.spec = {0.9f, 1.0f, 0.95f};
  return md;
}

std::vector<Case> cases() {
  std::vector<Case> c = {
      {"diffuse", desc(RF_MAT_DIFFUSE), false},
      {"rough_conductor_ggx_005", desc(RF_MAT_ROUGH_CONDUCTOR, 0.05f, 0.05f), false},
      {"rough_conductor_ggx_03", desc(RF_MAT_ROUGH_CONDUCTOR, 0.3f, 0.3f), false},
      {"rough_conductor_ggx_08", desc(RF_MAT_ROUGH_CONDUCTOR, 0.8f, 0.8f), false},
      {"rough_conductor_ggx_aniso", desc(RF_MAT_ROUGH_CONDUCTOR, 0.08f, 0.5f), false},
      {"rough_conductor_beckmann_02", desc(RF_MAT_ROUGH_CONDUCTOR, 0.2f, 0.2f, RF_DIST_BECKMANN), false},
      {"rough_conductor_beckmann_aniso", desc(RF_MAT_ROUGH_CONDUCTOR, 0.4f, 0.1f, RF_DIST_BECKMANN), false},
      {"rough_dielectric_ggx_03", desc(RF_MAT_ROUGH_DIELECTRIC, 0.3f, 0.3f), true},
      {"rough_dielectric_ggx_aniso", desc(RF_MAT_ROUGH_DIELECTRIC, 0.1f, 0.4f), true},
      {"rough_dielectric_beckmann_02", desc(RF_MAT_ROUGH_DIELECTRIC, 0.2f, 0.2f, RF_DIST_BECKMANN), true},
      {"plastic", desc(RF_MAT_PLASTIC), false},
      {"rough_plastic_ggx_02", desc(RF_MAT_ROUGH_PLASTIC, 0.2f, 0.2f), false},
      {"rough_plastic_beckmann_04", desc(RF_MAT_ROUGH_PLASTIC, 0.4f, 0.4f, RF_DIST_BECKMANN), false},
  };
  rf::MaterialDesc nl = desc(RF_MAT_ROUGH_PLASTIC, 0.3f, 0.3f);
  nl.nonlinear = true;
  c.push_back({"rough_plastic_nonlinear", nl, false});
  // principled over a grid of its parameters: each lobe at its ends and middle, alone and mixed
  struct P {
    const char* name;
    float roughness, anisotropic, metallic, spec_trans, spec_tint, sheen, sheen_tint, clearcoat, gloss, flatness;
  };
  const P grid[] = {
      {"principled_default", 0.5f, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {"principled_smooth", 0.1f, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {"principled_rough", 1.0f, 0, 0, 0, 0, 0, 0, 0, 0, 0},
      {"principled_metal", 0.3f, 0, 1, 0, 0, 0, 0, 0, 0, 0},
      {"principled_half_metal_aniso", 0.4f, 0.8f, 0.5f, 0, 0.5f, 0, 0, 0, 0, 0},
      {"principled_glass", 0.2f, 0, 0, 1, 0, 0, 0, 0, 0, 0},
      {"principled_half_glass", 0.5f, 0.5f, 0.2f, 0.5f, 0.3f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f},
      {"principled_sheen", 0.6f, 0, 0, 0, 0, 1, 1, 0, 0, 0},
      {"principled_clearcoat", 0.5f, 0, 0, 0, 0, 0, 0, 1, 0.9f, 0},
      {"principled_clearcoat_rough", 0.5f, 0, 0, 0, 0, 0, 0, 1, 0, 0},
      {"principled_flat", 0.7f, 0, 0, 0, 0, 0, 0, 0, 0, 1},
  };
  for (const P& g : grid) {
    rf::MaterialDesc md = desc(RF_MAT_PRINCIPLED);
    rf::MaterialDesc::Principled& p = md.principled;
    p.roughness = g.roughness, p.metallic = g.metallic, p.spec_trans = g.spec_trans, p.spec_tint = g.spec_tint;
    p.sheen = g.sheen, p.sheen_tint = g.sheen_tint, p.clearcoat = g.clearcoat, p.clearcoat_gloss = g.gloss;
    p.flatness = g.flatness;
    const float r2 = g.roughness * g.roughness, aspect = std::sqrt(1.0f - 0.9f * g.anisotropic);
    md.alpha_u = std::max(0.001f, r2 / aspect);
    md.alpha_v = std::max(0.001f, r2 * aspect);
    md.ior = 1.5f;
    c.push_back({g.name, md, g.spec_trans > 0});
  }
  // principledthin: each lobe alone and mixed; it has no inside, so from below too
  struct T {
    const char* name;
    float roughness, anisotropic, spec_trans, spec_tint, sheen, sheen_tint, flatness, diff_trans, eta;
  };
  const T thin[] = {
      {"thin_diffuse", 0.5f, 0, 0, 0, 0, 0, 0, 0, 1.5f},
      {"thin_glossy", 0.15f, 0, 0.6f, 0, 0, 0, 0, 0, 1.5f},
      {"thin_glass", 0.3f, 0, 1, 0, 0, 0, 0, 0, 1.45f},
      {"thin_translucent", 0.6f, 0, 0, 0, 0, 0, 0, 1.2f, 1.5f},
      {"thin_all_transmitted", 0.6f, 0, 0, 0, 0, 0, 0, 2.0f, 1.5f},
      {"thin_aniso_tinted", 0.4f, 0.7f, 0.6f, 0.5f, 0, 0, 0, 0, 1.5f},
      {"thin_mixed", 0.5f, 0.5f, 0.5f, 0.3f, 0.5f, 0.5f, 0.5f, 0.8f, 1.3f},
  };
  for (const T& g : thin) {
    rf::MaterialDesc md = desc(RF_MAT_PRINCIPLED_THIN);
    rf::MaterialDesc::Principled& p = md.principled;
    p.roughness = g.roughness, p.anisotropic = g.anisotropic, p.spec_trans = g.spec_trans, p.spec_tint = g.spec_tint;
    p.sheen = g.sheen, p.sheen_tint = g.sheen_tint, p.flatness = g.flatness, p.diff_trans = g.diff_trans;
    const float2 a = principled_alphas(g.roughness, g.anisotropic);
    md.alpha_u = a.x, md.alpha_v = a.y;
    md.ior = g.eta;
    c.push_back({g.name, md, true, g.spec_trans == 0});
  }
  return c;
}

std::vector<float3> incident(const Case& c) {
  std::vector<float3> w;
  for (float theta : {0.2f, 0.9f, 1.4f}) w.push_back(dir_from(theta, 0.7f));
  if (c.transmits)
    for (float theta : {0.3f, 1.0f}) {
      float3 d = dir_from(theta, 2.1f);
      w.push_back(make_float3(d.x, d.y, -d.z));
    }
  return w;
}

class BsdfCase : public ::testing::TestWithParam<Case> {};

// The non-delta part of each sampler fits its pdf (chi-square, significance 1 %, fixed seeds);
// samples that follow a delta lobe are set aside, as the pdf leaves them out.
TEST_P(BsdfCase, SamplerFitsItsPdf) {
  Compiled c = compile(GetParam().md);
  for (float3 wo : incident(GetParam())) {
    std::mt19937 lobe_rng(11);
    std::uniform_real_distribution<float> U(0.0f, 1.0f);
    auto res = rf::test::chi2_test(
        [&](float u1, float u2, float3& d) {
          RfBsdfSample s = bsdf_sample(&c.m, c.data.data(), wo, U(lobe_rng), u1, u2, RF_RADIANCE);
          d = s.wi;
          return s.pdf > 0.0f && !s.is_delta;
        },
        [&](float3 d) { return bsdf_pdf(&c.m, c.data.data(), wo, d); }, 400000, 16, 32);
    EXPECT_TRUE(res.passed) << GetParam().name << " wo.z " << wo.z << ": " << res.message;
  }
}

// weight = eval / pdf for every non-delta sample, and the adjoint relation LT relies on:
// f_radiance(a -> b) / |cos b| == f_importance(b -> a) / |cos a| (Veach 5.3.2; for reflection
// both are the same symmetric BSDF).
TEST_P(BsdfCase, WeightIsEvalOverPdfAndAdjointIsReciprocal) {
  Compiled c = compile(GetParam().md);
  const float* data = c.data.data();
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  int checked = 0, masked = 0;
  for (int i = 0; i < 4000; ++i) {
    float3 a = sample_uniform_sphere(U(rng), U(rng));
    if (!GetParam().transmits) a.z = std::fabs(a.z);
    if (std::fabs(a.z) < 1e-2f) continue;
    for (int mode : {RF_RADIANCE, RF_IMPORTANCE}) {
      RfBsdfSample s = bsdf_sample(&c.m, data, a, U(rng), U(rng), U(rng), mode);
      if (s.pdf < 1e-3f || s.is_delta || std::fabs(s.wi.z) < 1e-2f) continue;
      float3 f = bsdf_eval(&c.m, data, a, s.wi, mode);
      float p = bsdf_pdf(&c.m, data, a, s.wi);
      ASSERT_NEAR(p, s.pdf, 2e-3f * std::max(1.0f, s.pdf)) << GetParam().name;
      ASSERT_NEAR(s.weight.y, f.y / s.pdf, 2e-3f * std::max(1.0f, s.weight.y)) << GetParam().name;
      if (mode == RF_RADIANCE) {
        float3 fr = bsdf_eval(&c.m, data, s.wi, a, RF_IMPORTANCE);
        float l = f.x / std::fabs(s.wi.z), r = fr.x / std::fabs(a.z);
        ++checked;
        if (!GetParam().reciprocal) {
          // Mitsuba's facet masks may close one direction of a transmission (T.2): counted;
          // importance mode is the adjoint all the same (asserted below)
          const float back = bsdf_eval(&c.m, data, s.wi, a, RF_RADIANCE).x / std::fabs(a.z);
          masked += std::fabs(l - back) > 2e-3f * std::max(1.0f, l);
        }
        ASSERT_NEAR(l, r, 2e-3f * std::max(1.0f, l)) << GetParam().name << " a.z " << a.z << " b.z " << s.wi.z;
      }
    }
  }
  EXPECT_GT(checked, 500);
  RecordProperty("masked", masked);
  RecordProperty("checked", checked);
  EXPECT_LT(masked, checked / 10) << GetParam().name << ": not reciprocal in " << masked << " of " << checked;
}

// Directional albedo, estimated by the mean sample weight over all lobes in importance mode
// (energy flux), stays at most 1 (+ 5 standard errors; weights of these materials are <= 2).
TEST_P(BsdfCase, AlbedoIsAtMostOne) {
  Compiled c = compile(GetParam().md);
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  for (float3 wo : incident(GetParam())) {
    const int n = 100000;
    double acc = 0, acc2 = 0;
    for (int i = 0; i < n; ++i) {
      RfBsdfSample s = bsdf_sample(&c.m, c.data.data(), wo, U(rng), U(rng), U(rng), RF_IMPORTANCE);
      double w = s.pdf > 0.0f ? s.weight.y : 0.0;  // the channel with reflectance <= 1
      acc += w;
      acc2 += w * w;
    }
    double mean = acc / n, se = std::sqrt(std::max(0.0, acc2 / n - mean * mean) / n);
    EXPECT_LE(mean, 1.0 + 5.0 * se + 1e-3) << GetParam().name << " wo.z " << wo.z;
    EXPECT_GT(mean, 0.05) << GetParam().name << " reflects nothing";
  }
}

INSTANTIATE_TEST_SUITE_P(Materials, BsdfCase, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

// A broken sampler must fail the same test, or the test proves nothing.
TEST(Bsdf, ChiSquareRejectsAWrongPdf) {
  auto res = rf::test::chi2_test(
      [&](float u1, float u2, float3& d) {
        d = sample_cosine_hemisphere(u1, u2);
        return true;
      },
      [&](float3 d) { return d.z > 0.0f ? 1.0f / (2.0f * RF_PI) : 0.0f; });  // uniform: wrong
  EXPECT_FALSE(res.passed) << res.message;
  // ... and a microfacet pdf with the wrong roughness too.
  Compiled a = compile(desc(RF_MAT_ROUGH_CONDUCTOR, 0.3f, 0.3f)),
           b = compile(desc(RF_MAT_ROUGH_CONDUCTOR, 0.36f, 0.36f));
  float3 wo = dir_from(0.5f, 0.2f);
  auto res2 = rf::test::chi2_test(
      [&](float u1, float u2, float3& d) {
        RfBsdfSample s = bsdf_sample(&a.m, a.data.data(), wo, 0.5f, u1, u2, RF_RADIANCE);
        d = s.wi;
        return s.pdf > 0.0f;
      },
      [&](float3 d) { return bsdf_pdf(&b.m, b.data.data(), wo, d); }, 400000, 16, 32);
  EXPECT_FALSE(res2.passed) << res2.message;
}

TEST(Bsdf, DiffuseAlbedoIsTheReflectance) {
  // Uniform-hemisphere estimate: per-sample standard deviation below 2 * albedo, 5 sigma.
  Compiled c = compile(desc(RF_MAT_DIFFUSE));
  float3 wo = dir_from(0.7f, 1.0f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const int n = 100000;
  double acc = 0;
  for (int i = 0; i < n; ++i) {
    float z = U(rng), phi = 2.0f * RF_PI * U(rng), r = std::sqrt(1 - z * z);
    float3 wi = make_float3(r * std::cos(phi), r * std::sin(phi), z);
    acc += bsdf_eval(&c.m, nullptr, wo, wi, RF_RADIANCE).x * 2.0f * RF_PI;
  }
  EXPECT_NEAR(acc / n, 0.8, 5 * 2 * 0.8 / std::sqrt(n));
  EXPECT_TRUE(f3_is_zero(bsdf_eval(&c.m, nullptr, make_float3(0, 0, -1), make_float3(0, 0, 1), RF_RADIANCE)));
}

TEST(Bsdf, SmoothConductorReflectsWithItsFresnel) {
  rf::MaterialDesc md = desc(RF_MAT_MIRROR);
  md.albedo = {0.9f, 0.9f, 0.9f};
  Compiled c = compile(md);
  float3 wo = f3_normalize(make_float3(0.3f, -0.4f, 0.8f));
  RfBsdfSample s = bsdf_sample(&c.m, nullptr, wo, 0.3f, 0.1f, 0.7f, RF_RADIANCE);
  EXPECT_TRUE(s.is_delta);
  EXPECT_FLOAT_EQ(s.wi.x, -wo.x);
  EXPECT_FLOAT_EQ(s.wi.z, wo.z);
  EXPECT_NEAR(s.weight.x, 0.9f * fresnel_conductor(wo.z, 0.2f, 3.0f), 1e-6f);
  EXPECT_EQ(bsdf_pdf(&c.m, nullptr, wo, s.wi), 0.0f);
  // eta 0, k 1 (Mitsuba's material "none"): a perfect mirror at every angle.
  for (float c0 : {1.0f, 0.5f, 0.05f}) EXPECT_NEAR(fresnel_conductor(c0, 0.0f, 1.0f), 1.0f, 1e-6f);
  // Normal incidence: ((eta-1)^2 + k^2) / ((eta+1)^2 + k^2); a dielectric's 4 %.
  EXPECT_NEAR(fresnel_conductor(1.0f, 0.2f, 3.0f), (0.64f + 9.0f) / (1.44f + 9.0f), 1e-5f);
  EXPECT_NEAR(fresnel_conductor(1.0f, 1.5f, 0.0f), 0.04f, 1e-5f);
}

TEST(Bsdf, GlassObeysSnellAndConservesEnergy) {
  rf::MaterialDesc md = desc(RF_MAT_GLASS);
  md.albedo = md.spec = {1, 1, 1};
  Compiled c = compile(md);
  for (float theta : {0.0f, 0.5f, 1.0f, 1.5f}) {
    for (int side : {1, -1}) {
      float3 wo = dir_from(theta, 0.4f);
      wo.z *= side;
      float cos_t;
      float F = fresnel_dielectric(wo.z, 1.5f, &cos_t);
      ASSERT_GE(F, 0.0f);
      ASSERT_LE(F, 1.0f);
      RfBsdfSample r = bsdf_sample(&c.m, nullptr, wo, 0.0f, 0.5f, 0.5f, RF_RADIANCE);  // u_lobe 0: reflection
      EXPECT_NEAR(r.pdf, F, 1e-6f);
      if (F < 1.0f) {
        RfBsdfSample t = bsdf_sample(&c.m, nullptr, wo, 0.9999999f, 0.5f, 0.5f, RF_RADIANCE);
        ASSERT_TRUE(t.transmitted);
        EXPECT_NEAR(t.pdf, 1.0f - F, 1e-6f);
        EXPECT_NEAR(dot(t.wi, t.wi), 1.0f, 1e-5f);
        EXPECT_LT(t.wi.z * wo.z, 0.0f);
        float eta_o = side > 0 ? 1.0f : 1.5f, eta_i = side > 0 ? 1.5f : 1.0f;
        float sin_o = std::sqrt(std::max(0.0f, 1 - wo.z * wo.z)),
              sin_i = std::sqrt(std::max(0.0f, 1 - t.wi.z * t.wi.z));
        EXPECT_NEAR(eta_o * sin_o, eta_i * sin_i, 1e-5f);
        // radiance scaling (eta_o / eta_i)^2 across the interface; none for importance
        EXPECT_NEAR(t.weight.x, (eta_o / eta_i) * (eta_o / eta_i), 1e-5f);
        EXPECT_NEAR(bsdf_sample(&c.m, nullptr, wo, 0.9999999f, 0.5f, 0.5f, RF_IMPORTANCE).weight.x, 1.0f, 1e-6f);
        EXPECT_NEAR(bsdf_delta_lobe_prob(&c.m, nullptr, wo, t.wi, 0), 1.0f - F, 1e-6f);
        EXPECT_NEAR(bsdf_delta_lobe_prob(&c.m, nullptr, t.wi, wo, 0), 1.0f - F, 1e-4f);
      }
    }
  }
  float ct;
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.5f, &ct), 0.04f, 1e-6f);
  EXPECT_EQ(fresnel_dielectric(-std::cos(1.0f), 1.5f, &ct), 1.0f);  // total internal reflection
}

TEST(Bsdf, ThinDielectricPassesStraightThroughAndConservesEnergy) {
  rf::MaterialDesc md = desc(RF_MAT_THIN_DIELECTRIC);
  md.albedo = md.spec = {1, 1, 1};
  Compiled c = compile(md);
  for (float theta : {0.0f, 0.7f, 1.4f}) {
    float3 wo = dir_from(theta, 1.0f);
    float R = thin_reflectance(wo.z, 1.5f);
    // a slab reflects more than one interface: R = r + t^2 r / (1 - r^2) >= r
    EXPECT_GE(R, fresnel_r(wo.z, 1.5f));
    RfBsdfSample t = bsdf_sample(&c.m, nullptr, wo, 0.9999f, 0.5f, 0.5f, RF_RADIANCE);
    ASSERT_TRUE(t.transmitted);
    EXPECT_FLOAT_EQ(t.wi.x, -wo.x);
    EXPECT_FLOAT_EQ(t.wi.z, -wo.z);
    EXPECT_NEAR(t.pdf, 1.0f - R, 1e-6f);
    EXPECT_NEAR(t.weight.x, 1.0f, 1e-6f);
    RfBsdfSample r = bsdf_sample(&c.m, nullptr, wo, 0.0f, 0.5f, 0.5f, RF_RADIANCE);
    EXPECT_NEAR(r.pdf, R, 1e-6f);
  }
  // Normal incidence: r = 0.04, R = 2r / (1 + r) = 0.0769.
  EXPECT_NEAR(thin_reflectance(1.0f, 1.5f), 2 * 0.04f / 1.04f, 1e-5f);
}

// A nearly smooth rough dielectric reflects what Fresnel says (Monte Carlo, 5 sigma).
TEST(Bsdf, RoughDielectricApproachesFresnelAsRoughnessVanishes) {
  Compiled c = compile(desc(RF_MAT_ROUGH_DIELECTRIC, 0.005f, 0.005f));
  c.m.albedo = c.m.spec = make_float4(1, 1, 1, 0);
  std::mt19937 rng(29);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  for (float theta : {0.3f, 1.0f}) {
    float3 wo = dir_from(theta, 0.0f);
    const int n = 100000;
    int reflected = 0;
    double energy = 0;
    for (int i = 0; i < n; ++i) {
      RfBsdfSample s = bsdf_sample(&c.m, nullptr, wo, U(rng), U(rng), U(rng), RF_IMPORTANCE);
      if (s.pdf <= 0.0f) continue;
      reflected += !s.transmitted;
      energy += s.weight.x;
    }
    double F = fresnel_r(wo.z, 1.5f), p = static_cast<double>(reflected) / n;
    EXPECT_NEAR(p, F, 5 * std::sqrt(F * (1 - F) / n) + 2e-3) << theta;
    EXPECT_NEAR(energy / n, 1.0, 0.01) << theta;  // smooth: nothing lost to masking
  }
}

// A plastic's specular lobe carries F(cos) and its base the rest, less what the interface keeps:
// at normal incidence with a white base and nonlinear off, albedo = F + (1 - F)^2 / eta^2 /
// (1 - Fdr_int), the closed form of Mitsuba's smooth plastic.
TEST(Bsdf, PlasticAlbedoMatchesItsClosedForm) {
  rf::MaterialDesc md = desc(RF_MAT_PLASTIC);
  md.albedo = {1, 1, 1};
  md.spec = {1, 1, 1};
  Compiled c = compile(md);
  float3 wo = make_float3(0, 0, 1);
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  // the base's directional integral: int (1 - F(cos)) cos / pi dw, by its cosine samples
  const int n = 200000;
  double base = 0;
  for (int i = 0; i < n; ++i) base += 1.0 - fresnel_r(sample_cosine_hemisphere(U(rng), U(rng)).z, 1.5f);
  base /= n;
  double F = fresnel_r(1.0f, 1.5f);
  double expect = F + (1 - F) * base / (1.5 * 1.5) / (1 - c.m.fdr_int);
  double acc = 0;
  for (int i = 0; i < n; ++i) acc += bsdf_sample(&c.m, nullptr, wo, U(rng), U(rng), U(rng), RF_RADIANCE).weight.x;
  EXPECT_NEAR(acc / n, expect, 0.01);
  // Fdr of the inside of an ior-1.5 interface (d'Eon and Irving's fit gives 0.596).
  EXPECT_NEAR(c.m.fdr_int, 0.596f, 0.005f);
}

}  // namespace

namespace {

// A line of a Mitsuba eval table (scripts/principled_table.py) as numbers, and its first n
// (the parameters) as a key.
std::vector<double> table_numbers(const std::string& line) {
  std::istringstream ss(line);
  std::vector<double> v;
  for (double x; ss >> x;) v.push_back(x);
  return v;
}
std::string table_key(const std::vector<double>& v, int n) {
  std::ostringstream key;
  for (int i = 0; i < n; ++i) key << v[i] << ' ';
  return key.str();
}

// A principled-family BSDF of a table line loaded from XML as a scene file gives it: base_color
// v[0..2], eta v[eta], and the named parameters v[3..3+n) where not 0 (as Mitsuba's get_flag).
Compiled load_principled(const char* type, const std::vector<double>& v, int eta, const char* const* names, int n) {
  std::ostringstream xml;
  xml << "<scene version=\"3.0.0\"><sensor type=\"perspective\"/><shape type=\"rectangle\"><bsdf type=\"" << type
      << "\"><rgb name=\"base_color\" value=\"" << v[0] << ", " << v[1] << ", " << v[2] << "\"/>"
      << "<float name=\"eta\" value=\"" << v[eta] << "\"/>";
  for (int i = 0; i < n; ++i)
    if (v[3 + i] != 0) xml << "<float name=\"" << names[i] << "\" value=\"" << v[3 + i] << "\"/>";
  xml << "</bsdf></shape></scene>";
  const std::string path = ::testing::TempDir() + "/rf_" + type + ".xml";
  std::ofstream(path) << xml.str();
  rf::Scene s = rf::load_mitsuba_xml(path);
  EXPECT_EQ(s.materials.size(), 1u);
  return compile(s.materials.at(0));
}

}  // namespace

// principled_eval against Mitsuba 3.9.1's own eval of the same BSDF (scripts/principled_table.py,
// tests/data/principled/eval.txt): 12 parameter sets (each lobe alone and mixed, transmission
// from both sides), 40 direction pairs each, both transport modes. Each material is loaded from
// XML as a scene file gives it, so the parameter mapping (roughness and anisotropic to GGX
// alphas, eta) is checked too. Bound: 1e-4 relative (float arithmetic in a different order).
TEST(Bsdf, PrincipledEvalEqualsMitsuba) {
  std::ifstream in(std::string(RF_SOURCE_DIR) + "/tests/data/principled/eval.txt");
  ASSERT_TRUE(in) << "tests/data/principled/eval.txt";
  static const char* const names[] = {"roughness", "anisotropic", "metallic",        "spec_trans", "spec_tint",
                                      "sheen",     "sheen_tint",  "clearcoat",       "clearcoat_gloss", "flatness"};
  std::string line, last_params;
  Compiled c{};
  int checked = 0, nonzero = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<double> v = table_numbers(line);
    ASSERT_EQ(v.size(), 24u) << line;
    const std::string key = table_key(v, 14);
    if (key != last_params) {
      last_params = key;
      c = load_principled("principled", v, 13, names, 10);
    }
    const float3 wo = make_float3(static_cast<float>(v[14]), static_cast<float>(v[15]), static_cast<float>(v[16]));
    const float3 wi = make_float3(static_cast<float>(v[17]), static_cast<float>(v[18]), static_cast<float>(v[19]));
    const int mode = v[20] == 0 ? RF_RADIANCE : RF_IMPORTANCE;
    const float3 f = bsdf_eval(&c.m, c.data.data(), wo, wi, mode);
    const double expect[3] = {v[21], v[22], v[23]}, got[3] = {f.x, f.y, f.z};
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(got[k], expect[k], 1e-4 * std::max(1.0, std::fabs(expect[k])))
          << "channel " << k << " of: " << line;
    ++checked;
    nonzero += expect[0] + expect[1] + expect[2] > 0;
  }
  EXPECT_EQ(checked, 960);
  EXPECT_GT(nonzero, 400);  // most pairs reach a lobe: the table checks values, not zeros
}

// principled_thin_eval against Mitsuba 3.9.1's own principledthin (scripts/principled_table.py,
// tests/data/principled/thin_eval.txt): 10 parameter sets (each lobe alone and mixed, diff_trans
// up to 2, three etas), 40 direction pairs each from both sides, each material loaded from XML.
// Bound: 1e-4 relative, as for principled.
TEST(Bsdf, PrincipledThinEvalEqualsMitsuba) {
  std::ifstream in(std::string(RF_SOURCE_DIR) + "/tests/data/principled/thin_eval.txt");
  ASSERT_TRUE(in) << "tests/data/principled/thin_eval.txt";
  static const char* const names[] = {"roughness", "anisotropic", "spec_trans", "spec_tint",
                                      "sheen",     "sheen_tint",  "flatness",   "diff_trans"};
  std::string line, last_params;
  Compiled c{};
  int checked = 0, reflected = 0, transmitted = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<double> v = table_numbers(line);
    ASSERT_EQ(v.size(), 21u) << line;
    const std::string key = table_key(v, 12);
    if (key != last_params) {
      last_params = key;
      c = load_principled("principledthin", v, 11, names, 8);
    }
    const float3 wo = make_float3(static_cast<float>(v[12]), static_cast<float>(v[13]), static_cast<float>(v[14]));
    const float3 wi = make_float3(static_cast<float>(v[15]), static_cast<float>(v[16]), static_cast<float>(v[17]));
    // Mitsuba's value is the same in both modes; rayfilm's importance mode is its adjoint (T.2)
    const float3 f = bsdf_eval(&c.m, c.data.data(), wo, wi, RF_RADIANCE);
    const double expect[3] = {v[18], v[19], v[20]}, got[3] = {f.x, f.y, f.z};
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(got[k], expect[k], 1e-4 * std::max(1.0, std::fabs(expect[k]))) << "channel " << k << " of: " << line;
    ++checked;
    if (v[18] + v[19] + v[20] > 0) ++(wo.z * wi.z > 0 ? reflected : transmitted);
  }
  EXPECT_EQ(checked, 400);
  EXPECT_GT(reflected, 100);  // the table checks values, not zeros, on both sides
  EXPECT_GT(transmitted, 40);
}

// Bump and normal maps (rf_bump.h) against Mitsuba 3.9.1's own bumpmap and normalmap eval at
// random surface points (tests/data/maps/eval.txt, scripts/map_table.py): diffuse, rough
// conductor and principled, each one-sided, inside twosided and around twosided, two bump
// scales and a normal map; a rough dielectric; the flip_invalid_normals and shadowing
// switches; a constant normal map, plain and in twosided. The sample of each perturbed shading
// is checked too: weight = eval / pdf.
TEST(Bsdf, MapsEvalEqualMitsuba) {
  const std::string dir = std::string(RF_SOURCE_DIR) + "/tests/data/maps/";
  rf::CompiledScene cs = rf::compile_scene(rf::load_mitsuba_xml(dir + "maps.xml"));
  ASSERT_EQ(cs.materials.size(), 34u);
  std::ifstream in(dir + "eval.txt");
  ASSERT_TRUE(in) << "tests/data/maps/eval.txt";
  std::string line;
  int checked = 0, nonzero = 0, sampled = 0;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<float> v;
    for (float x; ss >> x;) v.push_back(x);
    ASSERT_EQ(v.size(), 24u) << line;
    auto vec = [&](int i) { return make_float3(v[i], v[i + 1], v[i + 2]); };
    const RfMaterial m = cs.materials.at(static_cast<size_t>(v[0]));
    ASSERT_TRUE(m.flags & RF_BSDF_MAPPED);
    const float3 ng = vec(1), ns = vec(4), dpdu = vec(7), dpdv = vec(10), wo = vec(15), wi = vec(18);
    const float2 uv = make_float2(v[13], v[14]);
    RfFrame u;
    u.n = ns;
    u.s = f3_normalize(dpdu - ns * dot(ns, dpdu));
    u.t = cross(ns, u.s);
    const int back = dot(wo, ng) < 0.0f;
    float3 f = f3_splat(0.0f);
    RfShading sh{};
    // the back of a one-sided BSDF absorbs (material_facing, rf_pt.h)
    if (!back || (m.flags & RF_BSDF_TWO_SIDED)) {
      sh = map_shading(cs.textures.data(), cs.data.data(), &m, uv, u, dpdu, dpdv, ng, back,
                       (m.flags & RF_BSDF_ORIENTED) != 0u, wo);
      const float3 wol = frame_to_local(sh.f, wo), wil = frame_to_local(sh.f, wi);
      f = bsdf_eval(&m, cs.data.data(), wol, wil, RF_RADIANCE) * shading_factor(sh, wi);
      // the sample through the same frame: its weight is its eval over its pdf
      for (int k = 0; k < 4; ++k) {
        RfBsdfSample bs = bsdf_sample(&m, cs.data.data(), wol, U(rng), U(rng), U(rng), RF_RADIANCE);
        if (bs.pdf <= 0.0f || bs.is_delta || f3_is_zero(bs.weight)) continue;
        const float3 e = bsdf_eval(&m, cs.data.data(), wol, bs.wi, RF_RADIANCE);
        const float p = bsdf_pdf(&m, cs.data.data(), wol, bs.wi);
        ASSERT_NEAR(bs.weight.x, e.x / p, 1e-3f * std::max(1.0f, e.x / p)) << line;
        ++sampled;
      }
    }
    const double expect[3] = {v[21], v[22], v[23]}, got[3] = {f.x, f.y, f.z};
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(got[k], expect[k], 2e-4 * std::max(1.0, std::fabs(expect[k]))) << "channel " << k << " of: " << line;
    ++checked;
    nonzero += expect[0] + expect[1] + expect[2] > 0;
  }
  EXPECT_EQ(checked, 816);
  EXPECT_GT(nonzero, 500);
  EXPECT_GT(sampled, 1000);
}

// The samplers of a mapped BSDF are unbiased for its integral, in both directions: the camera
// side's (the nested sampler in the frame of wo, its weight times the map's factor) and the
// light side's (the mixture over the frame's forms, rf_bump.h M.6, whose frame depends on the
// direction it samples). For each BSDF of tests/data/maps/maps.xml at random surface points,
// the mean sample weight is compared with the integral of the exact value over the sphere by
// uniform directions; both means are within 5 standard errors (combined) plus 2e-3, with fixed
// seeds. The light side's pdf, integrated the same way, is at most 1.
TEST(Bsdf, MapSamplersAreUnbiased) {
  const std::string dir = std::string(RF_SOURCE_DIR) + "/tests/data/maps/";
  rf::CompiledScene cs = rf::compile_scene(rf::load_mitsuba_xml(dir + "maps.xml"));
  const RfTexture* tex = cs.textures.data();
  const float* data = cs.data.data();
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  auto unit = [&](float3 v) { return f3_normalize(v); };
  auto rand_dir = [&]() { return sample_uniform_sphere(U(rng), U(rng)); };
  struct Mean {
    double s = 0, s2 = 0;
    int n = 0;
    void add(double x) { s += x, s2 += x * x, ++n; }
    double mean() const { return s / n; }
    double se() const { return std::sqrt(std::max(0.0, s2 / n - mean() * mean()) / n); }
  };
  const int kSamples = 10000, kUniform = 40000;
  int compared = 0, flipped_forms = 0;
  for (size_t mi = 0; mi < cs.materials.size(); ++mi) {
    const RfMaterial m = cs.materials[mi];
    const bool oriented = (m.flags & RF_BSDF_ORIENTED) != 0u;
    for (int j = 0; j < 4; ++j) {
      const float3 ng = rand_dir();
      const float3 ns = unit(ng + rand_dir() * 0.3f);
      const float3 a = unit(cross(ng, rand_dir())), c = unit(cross(ng, a));
      const float3 dpdu = a * (0.5f + 1.5f * U(rng)), dpdv = (c + a * (U(rng) - 0.5f)) * (0.5f + 1.5f * U(rng));
      const float2 uv = make_float2(1.5f * U(rng), 1.5f * U(rng));
      RfFrame u;
      u.n = ns;
      u.s = unit(dpdu - ns * dot(ns, dpdu));
      u.t = cross(ns, u.s);
      const int side = (j % 2 == 0 || (m.flags & RF_BSDF_TWO_SIDED)) ? (j < 2 ? 1 : -1) : 1;
      float3 w;  // the fixed direction, on the side of both normals
      do w = rand_dir();
      while (!(dot(w, ng) * side > 0.05f && dot(w, ns) * side > 0.05f));
      const RfMap mp = map_at(tex, data, &m, uv, u, dpdu, dpdv, ng, side < 0, oriented);
      bool form_changes = false;  // some direction with a value has a frame other than w's
      // camera side: w = wo; light side: w = wl
      for (int mode : {RF_RADIANCE, RF_IMPORTANCE}) {
        Mean smp, uni, pdf_int;
        const RfShading sh_w = map_shading_for(mp, w);
        for (int k = 0; k < kSamples; ++k) {
          RfBsdfSample bs;
          if (mode == RF_RADIANCE) {
            bs = bsdf_sample(&m, data, frame_to_local(sh_w.f, w), U(rng), U(rng), U(rng), RF_RADIANCE);
            bs.weight = bs.weight * shading_factor(sh_w, frame_to_world(sh_w.f, bs.wi));
          } else {
            bs = map_light_sample(&m, data, mp, w, U(rng), U(rng), U(rng)).bs;
          }
          const bool ok = bs.pdf > 0.0f && !bs.is_delta;
          smp.add(ok ? bs.weight.x + bs.weight.y + bs.weight.z : 0.0);
        }
        for (int k = 0; k < kUniform; ++k) {
          const float3 v = rand_dir();
          const RfShading sh = mode == RF_RADIANCE ? sh_w : map_shading_for(mp, v);
          const float3 wl = mode == RF_RADIANCE ? v : w;  // the light-side direction
          const float3 f =
              bsdf_eval(&m, data, frame_to_local(sh.f, w), frame_to_local(sh.f, v), mode) * shading_factor(sh, wl);
          uni.add((f.x + f.y + f.z) * 4.0 * M_PI);
          if (sh.state != sh_w.state && !f3_is_zero(f)) form_changes = true;
          if (mode == RF_IMPORTANCE) pdf_int.add(map_light_pdf(&m, data, mp, w, v) * 4.0 * M_PI);
        }
        const double tol = 5.0 * std::hypot(smp.se(), uni.se()) + 2e-3;
        EXPECT_NEAR(smp.mean(), uni.mean(), tol)
            << "material " << mi << " point " << j << (mode == RF_RADIANCE ? " camera side" : " light side");
        if (mode == RF_IMPORTANCE) {
          EXPECT_LT(pdf_int.mean(), 1.0 + 5.0 * pdf_int.se() + 1e-3) << "material " << mi;
        }
        ++compared;
      }
      flipped_forms += form_changes;
    }
  }
  EXPECT_EQ(compared, 34 * 4 * 2);
  EXPECT_GT(flipped_forms, 10);  // points where the sampled direction can change the frame
}

// Both sides of a mapped BSDF estimate the same transport, delta lobes included: the integral
// of h(wc) f(wc, wl) |cos wl| k(wl) over both directions, by the camera side (wc uniform on the
// sphere, wl from the path tracer's sampler in the frame of wc) and by the light side (wl
// uniform, wc from map_light_sample, its weight times |cos wl| / |cos wc| in the frame of wc,
// the shading-normal correction of rf_lt.h). The hit side is the arriving direction's on each
// side (a one-sided BSDF absorbs there on the back), and a sample crosses the geometric surface
// only through transmission, as in the integrators. Mirrors, a thin sheet (whose transmission
// leaves on the other side, with the frame turned over), a rough metal and smooth glass (the
// light side's importance adjoint carries its eta^2), in bump and normal maps, twosided outside
// and inside; the two estimates agree within 5 combined standard
// errors plus 1e-3, fixed seeds.
TEST(Bsdf, MapSidesAgreeWithDeltaLobes) {
  const std::string maps = std::string(RF_SOURCE_DIR) + "/tests/data/maps/";
  const std::string nrm = "<texture type=\"bitmap\" name=\"normalmap\"><string name=\"filename\" value=\"" + maps +
                          "normals.exr\"/><boolean name=\"raw\" value=\"true\"/></texture>";
  const std::string hts = "<texture type=\"bitmap\" name=\"h\"><string name=\"filename\" value=\"" + maps +
                          "heights.exr\"/><boolean name=\"raw\" value=\"true\"/></texture><float name=\"scale\" "
                          "value=\"0.3\"/>";
  const std::string mirror = "<bsdf type=\"conductor\"/>", thin = "<bsdf type=\"thindielectric\"/>",
                    rough = "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.3\"/></bsdf>",
                    glass = "<bsdf type=\"dielectric\"><float name=\"int_ior\" value=\"1.5\"/></bsdf>";
  const std::vector<std::string> bsdfs = {
      "<bsdf type=\"normalmap\">" + nrm + mirror + "</bsdf>",
      "<bsdf type=\"twosided\"><bsdf type=\"bumpmap\">" + hts + mirror + "</bsdf></bsdf>",
      "<bsdf type=\"normalmap\">" + nrm + "<bsdf type=\"twosided\">" + mirror + "</bsdf></bsdf>",
      "<bsdf type=\"normalmap\">" + nrm + thin + "</bsdf>",
      "<bsdf type=\"bumpmap\">" + hts + thin + "</bsdf>",
      "<bsdf type=\"twosided\"><bsdf type=\"normalmap\">" + nrm + rough + "</bsdf></bsdf>",
      "<bsdf type=\"normalmap\">" + nrm + glass + "</bsdf>",
      "<bsdf type=\"bumpmap\">" + hts + glass + "</bsdf>",
  };
  std::ostringstream xml;
  xml << "<scene version=\"3.0.0\"><sensor type=\"perspective\"/>";
  for (const std::string& b : bsdfs) xml << "<shape type=\"rectangle\">" << b << "</shape>";
  xml << "</scene>";
  const std::string path = ::testing::TempDir() + "/rf_map_sides.xml";
  std::ofstream(path) << xml.str();
  rf::CompiledScene cs = rf::compile_scene(rf::load_mitsuba_xml(path));
  ASSERT_EQ(cs.materials.size(), bsdfs.size());
  const RfTexture* tex = cs.textures.data();
  const float* data = cs.data.data();
  std::mt19937 rng(29);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  auto rand_dir = [&]() { return sample_uniform_sphere(U(rng), U(rng)); };
  auto h = [](float3 w) { return 1.0 + 0.6 * w.x + 0.3 * w.z; };
  auto k = [](float3 w) { return 1.0 - 0.5 * w.y + 0.4 * w.z; };
  const int kSamples = 100000;
  int compared = 0;
  for (size_t mi = 0; mi < cs.materials.size(); ++mi) {
    const RfMaterial m = cs.materials[mi];
    const bool oriented = (m.flags & RF_BSDF_ORIENTED) != 0u, two_sided = (m.flags & RF_BSDF_TWO_SIDED) != 0u;
    for (int j = 0; j < 3; ++j) {
      const float3 ng = rand_dir(), ns = f3_normalize(ng + rand_dir() * 0.25f);
      const float3 a = f3_normalize(cross(ng, rand_dir())), c = f3_normalize(cross(ng, a));
      const float3 dpdu = a * (0.5f + U(rng)), dpdv = (c + a * (U(rng) - 0.5f)) * (0.5f + U(rng));
      const float2 uv = make_float2(1.5f * U(rng), 1.5f * U(rng));
      RfFrame u;
      u.n = ns;
      u.s = f3_normalize(dpdu - ns * dot(ns, dpdu));
      u.t = cross(ns, u.s);
      // the map as seen by a direction arriving from w's side; none where a one-sided BSDF absorbs
      auto map_from = [&](float3 w, RfMap* mp) {
        const int back = dot(w, ng) < 0.0f;
        if (back && !two_sided) return false;
        *mp = map_at(tex, data, &m, uv, u, dpdu, dpdv, ng, back, oriented);
        return true;
      };
      // the integrators' rule: a sample crosses the geometric surface only through transmission
      auto crosses = [&](float3 w0, float3 w1) { return (dot(w0, ng) < 0.0f) != (dot(w1, ng) < 0.0f); };
      double cam = 0, cam2 = 0, light = 0, light2 = 0;
      for (int s = 0; s < kSamples; ++s) {
        double x = 0;
        const float3 wc = rand_dir();
        RfMap mp;
        if (map_from(wc, &mp)) {
          const RfShading sh = map_shading_for(mp, wc);
          RfBsdfSample bs = bsdf_sample(&m, data, frame_to_local(sh.f, wc), U(rng), U(rng), U(rng), RF_RADIANCE);
          const float3 wl = frame_to_world(sh.f, bs.wi);
          if (bs.pdf > 0.0f && crosses(wc, wl) == (bs.transmitted != 0)) {
            const float3 wt = bs.weight * shading_factor(sh, wl);
            x = (wt.x + wt.y + wt.z) * h(wc) * k(wl) * 4.0 * M_PI;
          }
        }
        cam += x, cam2 += x * x;
        x = 0;
        const float3 wl = rand_dir();
        if (map_from(wl, &mp)) {
          const RfMapSample ms = map_light_sample(&m, data, mp, wl, U(rng), U(rng), U(rng));
          if (ms.bs.pdf > 0.0f && crosses(wl, ms.bs.wi) == (ms.bs.transmitted != 0)) {
            const float3 wc2 = ms.bs.wi, n = ms.at.f.n;
            const double corr = std::fabs(dot(wl, n)) / std::max(1e-8f, std::fabs(dot(wc2, n)));
            x = (ms.bs.weight.x + ms.bs.weight.y + ms.bs.weight.z) * corr * h(wc2) * k(wl) * 4.0 * M_PI;
          }
        }
        light += x, light2 += x * x;
      }
      cam /= kSamples, light /= kSamples;
      const double se = std::sqrt((cam2 / kSamples - cam * cam + light2 / kSamples - light * light) / kSamples);
      EXPECT_NEAR(light, cam, 5.0 * se + 1e-3) << "BSDF " << mi << " point " << j << ": " << bsdfs[mi];
      EXPECT_GT(cam, 0.05) << "BSDF " << mi << " point " << j;  // the transport is not empty
      ++compared;
    }
  }
  EXPECT_EQ(compared, 24);
}

// blendbsdf (docs/materials.md B): material_at chooses the material of weight 1 with
// probability w, so that over the lobe number u the expected eval and pdf are the blend's,
// (1 - w) f_0 + w f_1 (B.1), nested blends included; and what it leaves of u for the chosen
// material's own lobe choice is uniform again (B.2). A midpoint grid of N values of u gives
// the expectation to within a grid step: the chosen fractions are exact to 1/N, the means
// (here of smooth functions of u's remainder) to a few 1/N.
TEST(Bsdf, BlendChoosesEachPartByItsWeight) {
  rf::Scene s;
  s.name = "blend";
  rf::MaterialDesc red = desc(RF_MAT_DIFFUSE), metal = desc(RF_MAT_ROUGH_CONDUCTOR, 0.2f, 0.2f),
                   plastic = desc(RF_MAT_ROUGH_PLASTIC, 0.3f, 0.3f);
  red.albedo = {0.9f, 0.1f, 0.1f};
  rf::MaterialDesc inner;  // 3: 0.7 red + 0.3 metal
  inner.type = RF_MAT_BLEND;
  inner.blend[0] = 0, inner.blend[1] = 1, inner.blend_weight = 0.3f, inner.blend_depth = 1;
  rf::MaterialDesc outer;  // 4: (1 - w) inner + w plastic, w a checkerboard's luminance at the hit
  outer.type = RF_MAT_BLEND;
  outer.blend[0] = 3, outer.blend[1] = 2, outer.blend_texture = 0, outer.blend_depth = 2;
  rf::TextureDesc checker;
  checker.type = RF_TEX_CHECKER;
  checker.color0 = {0.6f, 0.6f, 0.6f}, checker.color1 = {0.2f, 0.2f, 0.2f};
  s.textures = {checker};
  s.materials = {red, metal, plastic, inner, outer};
  rf::Mesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.indices = {0, 1, 2};
  tri.material = 4;
  s.meshes = {tri};
  rf::CompiledScene cs = rf::compile_scene(s);
  RfSceneView sc = rf::host_view(cs);
  RfSurface surf{};
  surf.tri = 0, surf.b1 = 0.2f, surf.b2 = 0.3f, surf.material = 4, surf.front = 1;
  const float w = luminance(texture_eval(sc.textures, sc.data, 0, surface_uv(&sc, surf)));
  ASSERT_NEAR(w, 0.6f, 1e-6f);  // (0.2, 0.3) is in the checkerboard's first square

  const float3 wo = f3_normalize(make_float3(0.3f, -0.2f, 0.9f)), wi = f3_normalize(make_float3(-0.4f, 0.1f, 0.8f));
  const float probs[3] = {(1 - w) * 0.7f, (1 - w) * 0.3f, w};  // red, metal, plastic
  float3 f_expect = f3_splat(0.0f);
  float pdf_expect = 0.0f;
  for (int k = 0; k < 3; ++k) {
    f_expect += bsdf_eval(&cs.materials[k], sc.data, wo, wi, RF_RADIANCE) * probs[k];
    pdf_expect += bsdf_pdf(&cs.materials[k], sc.data, wo, wi) * probs[k];
  }
  const int N = 1 << 14;
  int chosen[3] = {0, 0, 0};
  std::vector<float> rest[3];
  float3 f_mean = f3_splat(0.0f);
  double pdf_mean = 0;
  for (int i = 0; i < N; ++i) {
    float u = (i + 0.5f) / N;
    RfMaterial m = material_at(&sc, surf, &u);
    ASSERT_NE(m.type, RF_MAT_BLEND);
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    const int k = m.type == RF_MAT_DIFFUSE ? 0 : m.type == RF_MAT_ROUGH_CONDUCTOR ? 1 : 2;
    ++chosen[k];
    rest[k].push_back(u);
    f_mean += bsdf_eval(&m, sc.data, wo, wi, RF_RADIANCE) * (1.0f / N);
    pdf_mean += bsdf_pdf(&m, sc.data, wo, wi) / N;
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(chosen[k], probs[k] * N, 1.5) << "part " << k;
    // the remainder is uniform: its empirical distribution within a grid step or two of u's
    std::sort(rest[k].begin(), rest[k].end());
    const int n = static_cast<int>(rest[k].size());
    float worst = 0;
    for (int j = 0; j < n; ++j) worst = std::max(worst, std::fabs(rest[k][j] - (j + 0.5f) / n));
    EXPECT_LT(worst, 2.0f / n) << "part " << k << ": the lobe number left is not uniform";
  }
  const float fm[3] = {f_mean.x, f_mean.y, f_mean.z}, fe[3] = {f_expect.x, f_expect.y, f_expect.z};
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(fm[c], fe[c], 1e-3f * fe[c] + 1e-6f) << "channel " << c;
  EXPECT_NEAR(pdf_mean, pdf_expect, 1e-3 * pdf_expect);
}

// A twosided of two BSDFs (docs/materials.md B.4): material_at gives the front's material on
// the front and the back's, two-sided (mirrored), on the back, leaving the lobe number alone.
TEST(Bsdf, TwoFacedShowsEachSideItsMaterial) {
  rf::Scene s;
  s.name = "two-faced";
  rf::MaterialDesc front = desc(RF_MAT_DIFFUSE), back = desc(RF_MAT_ROUGH_CONDUCTOR, 0.2f, 0.2f), faced;
  front.two_sided = back.two_sided = true;
  faced.type = RF_MAT_TWO_FACED;
  faced.blend[0] = 0, faced.blend[1] = 1, faced.blend_depth = 1;
  s.materials = {front, back, faced};
  rf::Mesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.indices = {0, 1, 2};
  tri.material = 2;
  s.meshes = {tri};
  rf::CompiledScene cs = rf::compile_scene(s);
  RfSceneView sc = rf::host_view(cs);
  RfSurface surf{};
  surf.tri = 0, surf.b1 = 0.2f, surf.b2 = 0.3f, surf.material = 2;
  for (int side = 0; side < 2; ++side) {
    surf.front = side;
    float u = 0.375f;
    RfMaterial m = material_at(&sc, surf, &u);
    EXPECT_EQ(m.type, side ? RF_MAT_DIFFUSE : RF_MAT_ROUGH_CONDUCTOR) << "front " << side;
    EXPECT_TRUE(m.flags & RF_BSDF_TWO_SIDED);
    EXPECT_EQ(u, 0.375f);
    EXPECT_TRUE(material_facing(&m, surf));
  }
}

// principledthin's eta may be a texture (as in Mitsuba, unlike principled's): material_at
// looks it up at the hit into the ior, unclamped above 1 (docs/materials.md T).
TEST(Bsdf, PrincipledThinTexturedEtaIsLookedUpAtTheHit) {
  // a 2x1 float image of etas 1.2 and 1.8 (grey), as PFM: header, then rows bottom-up
  const std::string img = ::testing::TempDir() + "/rf_thin_eta.pfm";
  {
    std::ofstream f(img, std::ios::binary);
    f << "PF\n2 1\n-1.0\n";
    const float px[6] = {1.2f, 1.2f, 1.2f, 1.8f, 1.8f, 1.8f};
    f.write(reinterpret_cast<const char*>(px), sizeof(px));
  }
  const std::string path = ::testing::TempDir() + "/rf_thin_eta.xml";
  std::ofstream(path) << "<scene version=\"3.0.0\"><sensor type=\"perspective\"/><shape type=\"rectangle\">"
                         "<bsdf type=\"principledthin\"><float name=\"spec_trans\" value=\"0.5\"/>"
                         "<texture type=\"bitmap\" name=\"eta\"><string name=\"filename\" value=\""
                      << img << "\"/><string name=\"filter_type\" value=\"nearest\"/></texture></bsdf></shape></scene>";
  rf::CompiledScene cs = rf::compile_scene(rf::load_mitsuba_xml(path));
  RfSceneView sc = rf::host_view(cs);
  ASSERT_EQ(cs.materials.at(0).type, RF_MAT_PRINCIPLED_THIN);
  ASSERT_TRUE(cs.materials[0].flags & RF_BSDF_NEEDS_UV);
  std::set<float> seen;
  for (int tri = 0; tri < 2; ++tri)
    for (float b : {0.05f, 0.9f}) {
      RfSurface surf{};
      surf.tri = tri, surf.b1 = b, surf.b2 = 0.2f, surf.material = 0, surf.front = 1;
      float u = 0.5f;
      RfMaterial m = material_at(&sc, surf, &u);
      seen.insert(std::round(m.ior * 1000.0f) / 1000.0f);
    }
  EXPECT_EQ(seen, (std::set<float>{1.2f, 1.8f}));
}
