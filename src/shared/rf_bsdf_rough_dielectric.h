/* rf_bsdf_rough_dielectric.h: a rough interface between two dielectrics (Walter et al.
 * 2007, Mitsuba's `roughdielectric`): microfacet reflection and refraction, the lobe chosen
 * by the Fresnel term of the sampled facet. A non-delta lobe crosses the surface, so lights
 * and the camera behind it can be connected. Seen from either side; its frame keeps the
 * mesh's front side (wo.z < 0: the path is inside). Conventions: rf_bsdf_common.h. */
#ifndef RF_BSDF_ROUGH_DIELECTRIC_H
#define RF_BSDF_ROUGH_DIELECTRIC_H
#include "rf_bsdf_common.h"

RF_FN uint rough_dielectric_flags(void) {
  return RF_BSDF_SMOOTH | RF_BSDF_TRANSMISSION | RF_BSDF_TWO_SIDED | RF_BSDF_ORIENTED;
}

/* The half vector of (wo, wi), in the upper hemisphere; eta_out the relative ior. */
RF_FN float3 rough_dielectric_half(const RfMaterial* m, float3 wo, float3 wi, float* eta_out) {
  int reflect = wo.z * wi.z > 0.0f;
  float eta = wo.z > 0.0f ? m->ior : 1.0f / m->ior;
  *eta_out = eta;
  float3 h = f3_normalize(reflect ? wo + wi : wo + wi * eta);
  return h.z < 0.0f ? -h : h;
}

RF_FN float3 rough_dielectric_eval(const RfMaterial* m, float3 wo, float3 wi, int mode) {
  if (wo.z == 0.0f || wi.z == 0.0f) return f3_splat(0.0f);
  RfMicrofacet md = material_microfacet(m);
  float eta;
  float3 h = rough_dielectric_half(m, wo, wi, &eta);
  float D = microfacet_d(md, h);
  float G = microfacet_g(md, wo, wi, h);
  float F = fresnel_r(dot(wo, h), m->ior);
  if (wo.z * wi.z > 0.0f) return f4_xyz(m->albedo) * (F * D * G / (4.0f * fabs(wo.z)));
  float dwo = dot(wo, h), dwi = dot(wi, h);
  float den = dwo + eta * dwi;
  float scale = mode == RF_RADIANCE ? 1.0f / (eta * eta) : 1.0f;
  float v = fabs((1.0f - F) * D * G * eta * eta * dwo * dwi / (wo.z * den * den)) * scale;
  return f4_xyz(m->spec) * v;
}

RF_FN float rough_dielectric_pdf(const RfMaterial* m, float3 wo, float3 wi) {
  if (wo.z == 0.0f || wi.z == 0.0f) return 0.0f;
  RfMicrofacet md = material_microfacet(m);
  float eta;
  float3 h = rough_dielectric_half(m, wo, wi, &eta);
  float F = fresnel_r(dot(wo, h), m->ior);
  float3 v = wo.z > 0.0f ? wo : -wo;
  /* the facet must face both directions as the lobe requires */
  if (dot(v, h) <= 0.0f) return 0.0f;
  float pm = microfacet_pdf(md, v, h);
  if (wo.z * wi.z > 0.0f) {
    if (dot(wi, h) * wi.z <= 0.0f) return 0.0f;
    return pm * F / (4.0f * fabs(dot(wo, h)));
  }
  float dwo = dot(wo, h), dwi = dot(wi, h);
  if (dwo * dwi >= 0.0f) return 0.0f;
  float den = dwo + eta * dwi;
  return pm * (1.0f - F) * eta * eta * fabs(dwi) / (den * den);
}

RF_FN RfBsdfSample rough_dielectric_sample(const RfMaterial* m, float3 wo, float u_lobe, float u1, float u2, int mode) {
  RfBsdfSample s = bsdf_sample_none();
  if (wo.z == 0.0f) return s;
  float3 v = wo.z > 0.0f ? wo : -wo;
  float3 h = microfacet_sample(material_microfacet(m), v, u1, u2);
  float ci = dot(wo, h);
  float cos_t;
  float F = fresnel_dielectric(ci, m->ior, &cos_t);
  if (u_lobe < F) {
    s.wi = h * (2.0f * ci) - wo;
    if (s.wi.z * wo.z <= 0.0f) return s;
  } else {
    s.wi = refract_facet(wo, h, ci, cos_t, m->ior);
    if (s.wi.z * wo.z >= 0.0f) return s;
    s.transmitted = 1;
  }
  s.pdf = rough_dielectric_pdf(m, wo, s.wi);
  if (s.pdf > 0.0f) s.weight = rough_dielectric_eval(m, wo, s.wi, mode) * (1.0f / s.pdf);
  return s;
}

#endif
