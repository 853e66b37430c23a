/* rf_bsdf_conductor.h: metals (Mitsuba's `conductor` and `roughconductor`): the exact
 * unpolarized conductor Fresnel term of the complex index eta + i k per channel, times
 * `specular_reflectance` (albedo); the smooth one is a delta reflection, the rough one a
 * microfacet lobe D G F / (4 cos_o) sampled through its distribution's sampler.
 * Conventions: rf_bsdf_common.h. */
#ifndef RF_BSDF_CONDUCTOR_H
#define RF_BSDF_CONDUCTOR_H
#include "rf_bsdf_common.h"

RF_FN uint conductor_flags(int rough) { return rough ? RF_BSDF_SMOOTH : RF_BSDF_DELTA; }

RF_FN float3 conductor_fresnel(const RfMaterial* m, float c) {
  return make_float3(fresnel_conductor(c, m->eta.x, m->k.x), fresnel_conductor(c, m->eta.y, m->k.y),
                     fresnel_conductor(c, m->eta.z, m->k.z));
}

RF_FN RfBsdfSample conductor_sample(const RfMaterial* m, float3 wo) {
  RfBsdfSample s = bsdf_sample_none();
  s.wi = reflect_z(wo);
  s.pdf = 1.0f;
  s.is_delta = 1;
  s.weight = wo.z > 0.0f ? f4_xyz(m->albedo) * conductor_fresnel(m, wo.z) : f3_splat(0.0f);
  return s;
}

RF_FN float3 rough_conductor_eval(const RfMaterial* m, float3 wo, float3 wi) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return f3_splat(0.0f);
  float3 h;
  float dg = microfacet_reflection(material_microfacet(m), wo, wi, &h);
  return conductor_fresnel(m, dot(wi, h)) * f4_xyz(m->albedo) * dg;
}

RF_FN float rough_conductor_pdf(const RfMaterial* m, float3 wo, float3 wi) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  return microfacet_reflection_pdf(material_microfacet(m), wo, wi);
}

RF_FN RfBsdfSample rough_conductor_sample(const RfMaterial* m, float3 wo, float u1, float u2) {
  RfBsdfSample s = bsdf_sample_none();
  if (wo.z <= 0.0f) return s;
  float3 h = microfacet_sample(material_microfacet(m), wo, u1, u2);
  s.wi = h * (2.0f * dot(wo, h)) - wo;
  if (s.wi.z <= 0.0f) return s;
  s.pdf = rough_conductor_pdf(m, wo, s.wi);
  if (s.pdf > 0.0f) s.weight = rough_conductor_eval(m, wo, s.wi) * (1.0f / s.pdf);
  return s;
}

#endif
