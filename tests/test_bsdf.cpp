// BSDFs: sample/eval/pdf consistency, chi-square fit, energy, reciprocity, Fresnel and Snell.
#include <gtest/gtest.h>

#include <random>

#include "chi2.h"
#include "shared/rf_bsdf.h"

namespace {

RfMaterial material(int type, float r, float g, float b, float ior = 1.5f) {
  RfMaterial m{};
  m.type = type;
  m.albedo = make_float4(r, g, b, 0.0f);
  m.ior = ior;
  return m;
}

float3 dir_from(float theta, float phi) {
  return make_float3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
}

}  // namespace

TEST(Bsdf, DiffuseSamplerFitsItsPdf) {
  RfMaterial m = material(RF_MAT_DIFFUSE, 0.8f, 0.5f, 0.2f);
  for (float theta : {0.1f, 0.8f, 1.4f}) {
    float3 wo = dir_from(theta, 0.3f);
    auto res = rf::test::chi2_test(
        [&](float u1, float u2, float3& d) {
          RfBsdfSample s = bsdf_sample(m, wo, 0.5f, u1, u2, RF_RADIANCE);
          d = s.wi;
          return s.pdf > 0.0f;
        },
        [&](float3 d) { return bsdf_pdf(m, wo, d); });
    EXPECT_TRUE(res.passed) << "theta " << theta << ": " << res.message;
  }
}

// A broken sampler must fail the same test, or the test proves nothing.
TEST(Bsdf, ChiSquareRejectsAWrongPdf) {
  auto res = rf::test::chi2_test(
      [&](float u1, float u2, float3& d) {
        d = sample_cosine_hemisphere(u1, u2);
        return true;
      },
      [&](float3 d) { return d.z > 0.0f ? 1.0f / (2.0f * RF_PI) : 0.0f; });  // uniform: wrong
  EXPECT_FALSE(res.passed) << res.message;
}

TEST(Bsdf, DiffuseWeightEqualsEvalOverPdfAndIsReciprocal) {
  RfMaterial m = material(RF_MAT_DIFFUSE, 0.8f, 0.5f, 0.2f);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  for (int i = 0; i < 1000; ++i) {
    float3 wo = sample_cosine_hemisphere(U(rng), U(rng));
    if (wo.z < 1e-3f) continue;
    RfBsdfSample s = bsdf_sample(m, wo, U(rng), U(rng), U(rng), RF_RADIANCE);
    if (s.pdf < 1e-4f) continue;
    float3 f = bsdf_eval(m, wo, s.wi);
    EXPECT_NEAR(s.weight.x, f.x / s.pdf, 1e-4f);
    EXPECT_NEAR(s.weight.z, f.z / s.pdf, 1e-4f);
    // f(wo, wi) / cos(wi) == f(wi, wo) / cos(wo)
    float3 fr = bsdf_eval(m, s.wi, wo);
    EXPECT_NEAR(f.y / s.wi.z, fr.y / wo.z, 1e-4f);
  }
}

TEST(Bsdf, DiffuseAlbedoIsTheReflectance) {
  // Monte Carlo estimate of the directional albedo with uniform hemisphere samples:
  // per-sample standard deviation is below 2 * albedo, so 5 sigma at n = 100000 is ~0.03.
  RfMaterial m = material(RF_MAT_DIFFUSE, 0.8f, 0.5f, 0.2f);
  float3 wo = dir_from(0.7f, 1.0f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const int n = 100000;
  double acc = 0;
  for (int i = 0; i < n; ++i) {
    float z = U(rng), phi = 2.0f * RF_PI * U(rng), r = std::sqrt(1 - z * z);
    float3 wi = make_float3(r * std::cos(phi), r * std::sin(phi), z);
    acc += bsdf_eval(m, wo, wi).x * 2.0f * RF_PI;
  }
  EXPECT_NEAR(acc / n, 0.8, 5 * 2 * 0.8 / std::sqrt(n));
  // Below the surface it reflects nothing.
  EXPECT_TRUE(f3_is_zero(bsdf_eval(m, make_float3(0, 0, -1), make_float3(0, 0, 1))));
}

TEST(Bsdf, MirrorReflectsAboutTheNormal) {
  RfMaterial m = material(RF_MAT_MIRROR, 0.9f, 0.9f, 0.9f);
  float3 wo = f3_normalize(make_float3(0.3f, -0.4f, 0.8f));
  RfBsdfSample s = bsdf_sample(m, wo, 0.3f, 0.1f, 0.7f, RF_RADIANCE);
  EXPECT_TRUE(s.is_delta);
  EXPECT_FLOAT_EQ(s.wi.x, -wo.x);
  EXPECT_FLOAT_EQ(s.wi.y, -wo.y);
  EXPECT_FLOAT_EQ(s.wi.z, wo.z);
  EXPECT_FLOAT_EQ(s.weight.x, 0.9f);
  EXPECT_EQ(bsdf_pdf(m, wo, s.wi), 0.0f);
}

TEST(Bsdf, GlassObeysSnellAndConservesEnergy) {
  RfMaterial m = material(RF_MAT_GLASS, 1.0f, 1.0f, 1.0f, 1.5f);
  for (float theta : {0.0f, 0.5f, 1.0f, 1.5f}) {
    for (int side : {1, -1}) {
      float3 wo = dir_from(theta, 0.4f);
      wo.z *= side;
      float cos_t;
      float F = fresnel_dielectric(wo.z, 1.5f, &cos_t);
      ASSERT_GE(F, 0.0f);
      ASSERT_LE(F, 1.0f);
      RfBsdfSample r = bsdf_sample(m, wo, 0.0f, 0.5f, 0.5f, RF_RADIANCE);  // u_lobe 0: reflection
      EXPECT_NEAR(r.pdf, F, 1e-6f);
      if (F < 1.0f) {
        RfBsdfSample t = bsdf_sample(m, wo, 0.9999999f, 0.5f, 0.5f, RF_RADIANCE);
        ASSERT_TRUE(t.transmitted);
        EXPECT_NEAR(t.pdf, 1.0f - F, 1e-6f);
        EXPECT_NEAR(dot(t.wi, t.wi), 1.0f, 1e-5f);
        EXPECT_LT(t.wi.z * wo.z, 0.0f);  // crosses the surface
        float eta_o = side > 0 ? 1.0f : 1.5f, eta_i = side > 0 ? 1.5f : 1.0f;
        float sin_o = std::sqrt(std::max(0.0f, 1 - wo.z * wo.z)),
              sin_i = std::sqrt(std::max(0.0f, 1 - t.wi.z * t.wi.z));
        EXPECT_NEAR(eta_o * sin_o, eta_i * sin_i, 1e-5f);
        // radiance scaling (eta_o / eta_i)^2 across the interface; none for importance
        EXPECT_NEAR(t.weight.x, (eta_o / eta_i) * (eta_o / eta_i), 1e-5f);
        EXPECT_NEAR(bsdf_sample(m, wo, 0.9999999f, 0.5f, 0.5f, RF_IMPORTANCE).weight.x, 1.0f, 1e-6f);
        // both directions of a delta vertex share the lobe probability
        EXPECT_NEAR(bsdf_delta_lobe_prob(m, wo, t.wi), 1.0f - F, 1e-6f);
        EXPECT_NEAR(bsdf_delta_lobe_prob(m, t.wi, wo), 1.0f - F, 1e-4f);
      }
    }
  }
  // Normal incidence: F = ((n - 1) / (n + 1))^2 = 0.04 for n = 1.5.
  float ct;
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.5f, &ct), 0.04f, 1e-6f);
  // Total internal reflection beyond the critical angle (asin(1/1.5) = 41.8 degrees) inside.
  EXPECT_EQ(fresnel_dielectric(-std::cos(1.0f), 1.5f, &ct), 1.0f);
}

namespace {
RfMaterial rough_conductor(float alpha, float eta = 0.2f, float k = 3.0f) {
  RfMaterial m = material(RF_MAT_ROUGH_CONDUCTOR, 1.0f, 1.0f, 1.0f);
  m.alpha = alpha;
  m.eta = make_float4(eta, eta * 1.5f, eta * 2.0f, 0.0f);
  m.k = make_float4(k, k * 0.8f, k * 0.6f, 0.0f);
  return m;
}
}  // namespace

TEST(Bsdf, RoughConductorSamplerFitsItsPdf) {
  for (float alpha : {0.05f, 0.3f, 0.8f})
    for (float theta : {0.2f, 0.9f, 1.4f}) {
      RfMaterial m = rough_conductor(alpha);
      float3 wo = dir_from(theta, 0.7f);
      auto res = rf::test::chi2_test(
          [&](float u1, float u2, float3& d) {
            RfBsdfSample s = bsdf_sample(m, wo, 0.5f, u1, u2, RF_RADIANCE);
            d = s.wi;
            return s.pdf > 0.0f;
          },
          [&](float3 d) { return bsdf_pdf(m, wo, d); }, 400000, 16, 32);
      EXPECT_TRUE(res.passed) << "alpha " << alpha << " theta " << theta << ": " << res.message;
    }
}

TEST(Bsdf, RoughConductorIsReciprocalAndConservesEnergy) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  RfMaterial m = rough_conductor(0.4f);
  for (int i = 0; i < 2000; ++i) {
    float3 a = sample_cosine_hemisphere(U(rng), U(rng)), b = sample_cosine_hemisphere(U(rng), U(rng));
    if (a.z < 1e-2f || b.z < 1e-2f) continue;
    float3 fab = bsdf_eval(m, a, b), fba = bsdf_eval(m, b, a);
    ASSERT_NEAR(fab.x / b.z, fba.x / a.z, 1e-3f * std::max(1.0f, fab.x / b.z));
    // the sample weight is eval / pdf
    RfBsdfSample s = bsdf_sample(m, a, 0.5f, U(rng), U(rng), RF_RADIANCE);
    if (s.pdf > 1e-3f) {
      float3 f = bsdf_eval(m, a, s.wi);
      ASSERT_NEAR(s.weight.y, f.y / s.pdf, 1e-3f * std::max(1.0f, s.weight.y));
    }
  }
  // A perfect reflector (eta 0, k 1: F = 1): the directional albedo is at most 1 and, for a
  // smooth surface, close to it (single-scattering GGX loses energy as roughness grows).
  // Estimated by importance sampling: mean of the weights; bound 5 sigma (weights <= 1).
  for (float alpha : {0.05f, 0.5f}) {
    RfMaterial mirror_like = rough_conductor(alpha, 0.0f, 1.0f);
    mirror_like.eta = make_float4(0.0f, 0.0f, 0.0f, 0.0f);
    mirror_like.k = make_float4(1.0f, 1.0f, 1.0f, 0.0f);
    float3 wo = dir_from(0.6f, 0.2f);
    const int n = 100000;
    double acc = 0;
    for (int i = 0; i < n; ++i) acc += bsdf_sample(mirror_like, wo, 0.5f, U(rng), U(rng), RF_RADIANCE).weight.x;
    double albedo = acc / n;
    EXPECT_LE(albedo, 1.0 + 5.0 / std::sqrt(n)) << alpha;
    if (alpha < 0.1f) {
      EXPECT_GT(albedo, 0.97) << alpha;
    }
  }
  // The conductor's Fresnel term at normal incidence: ((eta-1)^2 + k^2) / ((eta+1)^2 + k^2).
  EXPECT_NEAR(fresnel_conductor(1.0f, 0.2f, 3.0f), (0.64f + 9.0f) / (1.44f + 9.0f), 1e-5f);
  EXPECT_NEAR(fresnel_conductor(1.0f, 1.5f, 0.0f), 0.04f, 1e-5f);  // a dielectric's 4 %
}
