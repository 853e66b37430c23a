/* rf_bsdf_plastic.h: a dielectric coat over a diffuse base (Mitsuba's `plastic` and
 * `roughplastic`). The smooth coat is a delta reflection; the rough one a microfacet lobe.
 * Light reaches the base through the coat (Fresnel, or for the rough coat a precomputed
 * transmittance table) and leaves it the same way, with the internal reflections of the
 * coat folded into the base color (fdr_int; `nonlinear` tints by the albedo as Mitsuba).
 * Sampling picks the coat with a probability from the Fresnel (or table) reflectance and
 * the specular sampling weight in spec.w. Conventions: rf_bsdf_common.h. */
#ifndef RF_BSDF_PLASTIC_H
#define RF_BSDF_PLASTIC_H
#include "rf_bsdf_common.h"

#define RF_ROUGH_TABLE_SIZE 64 /* rough plastic: external transmittance at cos = i / 63 */

RF_FN uint plastic_flags(int rough) { return rough ? RF_BSDF_SMOOTH : RF_BSDF_SMOOTH | RF_BSDF_DELTA; }

/* Rough plastic: the coat's transmittance at cosine c, from the table in the scene's data. */
RF_FN float rough_transmittance(RF_GLOBAL const float* data, int table, float c) {
  float x = clamp(c, 0.0f, 1.0f) * (float)(RF_ROUGH_TABLE_SIZE - 1);
  int i = (int)x;
  if (i > RF_ROUGH_TABLE_SIZE - 2) i = RF_ROUGH_TABLE_SIZE - 2;
  float t = x - (float)i;
  return data[table + i] * (1.0f - t) + data[table + i + 1] * t;
}
/* The probability of sampling the coat from wo (cos_o > 0). */
RF_FN float plastic_spec_prob(const RfMaterial* m, RF_GLOBAL const float* data, float cos_o) {
  float r = m->type == RF_MAT_PLASTIC ? fresnel_r(cos_o, m->ior) : 1.0f - rough_transmittance(data, m->table, cos_o);
  float ps = r * m->spec.w, pd = (1.0f - r) * (1.0f - m->spec.w);
  return ps + pd > 0.0f ? ps / (ps + pd) : 0.0f;
}
/* The diffuse base seen through the interface (f * cos wi, without the interface
   transmittances). */
RF_FN float3 plastic_base(const RfMaterial* m, float cos_wi) {
  float3 a = f4_xyz(m->albedo);
  float3 den = m->nonlinear ? f3_splat(1.0f) - a * m->fdr_int : f3_splat(1.0f - m->fdr_int);
  return a / den * (cos_wi * RF_INV_PI / (m->ior * m->ior));
}

/* Smooth plastic: the coat's probability stands in for its delta's density in MIS. */
RF_FN float plastic_delta_lobe_prob(const RfMaterial* m, RF_GLOBAL const float* data, float3 wo) {
  return plastic_spec_prob(m, data, fabs(wo.z));
}

RF_FN float3 plastic_eval(const RfMaterial* m, RF_GLOBAL const float* data, float3 wo, float3 wi) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return f3_splat(0.0f);
  if (m->type == RF_MAT_PLASTIC) {
    float t = (1.0f - fresnel_r(wo.z, m->ior)) * (1.0f - fresnel_r(wi.z, m->ior));
    return plastic_base(m, wi.z) * t;
  }
  float3 h;
  float dg = microfacet_reflection(material_microfacet(m), wo, wi, &h);
  float3 spec = f4_xyz(m->spec) * (fresnel_r(dot(wo, h), m->ior) * dg);
  float t = rough_transmittance(data, m->table, wo.z) * rough_transmittance(data, m->table, wi.z);
  return spec + plastic_base(m, wi.z) * t;
}

RF_FN float plastic_pdf(const RfMaterial* m, RF_GLOBAL const float* data, float3 wo, float3 wi) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  float ps = plastic_spec_prob(m, data, wo.z);
  if (m->type == RF_MAT_PLASTIC) return (1.0f - ps) * pdf_cosine_hemisphere(wi.z);
  return ps * microfacet_reflection_pdf(material_microfacet(m), wo, wi) + (1.0f - ps) * pdf_cosine_hemisphere(wi.z);
}

RF_FN RfBsdfSample plastic_sample(const RfMaterial* m, RF_GLOBAL const float* data, float3 wo, float u_lobe, float u1,
                                  float u2) {
  RfBsdfSample s = bsdf_sample_none();
  if (wo.z <= 0.0f) return s;
  float ps = plastic_spec_prob(m, data, wo.z);
  if (m->type == RF_MAT_PLASTIC && u_lobe < ps) {
    s.wi = reflect_z(wo);
    s.pdf = ps;
    s.is_delta = 1;
    s.weight = f4_xyz(m->spec) * (fresnel_r(wo.z, m->ior) / ps);
    return s;
  }
  if (u_lobe < ps) {
    float3 h = microfacet_sample(material_microfacet(m), wo, u1, u2);
    s.wi = h * (2.0f * dot(wo, h)) - wo;
    if (s.wi.z <= 0.0f) return s;
  } else {
    s.wi = sample_cosine_hemisphere(u1, u2);
  }
  s.pdf = plastic_pdf(m, data, wo, s.wi);
  if (s.pdf > 0.0f) s.weight = plastic_eval(m, data, wo, s.wi) * (1.0f / s.pdf);
  return s;
}

#endif
