/* rf_bsdf_dielectric.h: interfaces between two dielectrics: the smooth one (Mitsuba's
 * `dielectric`: delta reflection and refraction chosen by the Fresnel term) and the thin
 * sheet (`thindielectric`: reflection with the inter-reflections inside the sheet, and
 * transmission straight through). Both are seen from either side; the smooth one knows which
 * side is inside (its frame keeps the mesh's front side, wo.z < 0 means the path is inside).
 * Conventions: rf_bsdf_common.h. */
#ifndef RF_BSDF_DIELECTRIC_H
#define RF_BSDF_DIELECTRIC_H
#include "rf_bsdf_common.h"

RF_FN uint dielectric_flags(void) { return RF_BSDF_DELTA | RF_BSDF_TWO_SIDED | RF_BSDF_ORIENTED; }
RF_FN uint thin_dielectric_flags(void) { return RF_BSDF_DELTA | RF_BSDF_TWO_SIDED; }

/* Thin dielectric: reflectance including the inter-reflections inside the sheet. */
RF_FN float thin_reflectance(float cos_i, float eta) {
  float R = fresnel_r(fabs(cos_i), eta);
  if (R < 1.0f) R += (1.0f - R) * (1.0f - R) * R / (1.0f - R * R);
  return R;
}

/* The probability of the lobe a sample from wo to wi followed (reflection or transmission). */
RF_FN float dielectric_delta_lobe_prob(const RfMaterial* m, float3 wo, float3 wi) {
  float F = fresnel_r(wo.z, m->ior);
  return wo.z * wi.z > 0.0f ? F : 1.0f - F;
}
RF_FN float thin_dielectric_delta_lobe_prob(const RfMaterial* m, float3 wo, float3 wi) {
  float R = thin_reflectance(wo.z, m->ior);
  return wo.z * wi.z > 0.0f ? R : 1.0f - R;
}

RF_FN RfBsdfSample dielectric_sample(const RfMaterial* m, float3 wo, float u_lobe, int mode) {
  RfBsdfSample s = bsdf_sample_none();
  float cos_t;
  float F = fresnel_dielectric(wo.z, m->ior, &cos_t);
  s.is_delta = 1;
  if (u_lobe < F) {
    s.wi = reflect_z(wo);
    s.pdf = F;
    s.weight = f4_xyz(m->albedo);
  } else {
    /* refraction: eta_rel is the ratio of the ior on the side of wi to that of wo */
    float eta_rel = wo.z > 0.0f ? m->ior : 1.0f / m->ior;
    float inv = 1.0f / eta_rel;
    s.wi = make_float3(-wo.x * inv, -wo.y * inv, wo.z > 0.0f ? -cos_t : cos_t);
    s.pdf = 1.0f - F;
    s.transmitted = 1;
    s.weight = mode == RF_RADIANCE ? f4_xyz(m->spec) * (inv * inv) : f4_xyz(m->spec);
  }
  return s;
}

RF_FN RfBsdfSample thin_dielectric_sample(const RfMaterial* m, float3 wo, float u_lobe) {
  RfBsdfSample s = bsdf_sample_none();
  float R = thin_reflectance(wo.z, m->ior);
  s.is_delta = 1;
  if (u_lobe < R) {
    s.wi = reflect_z(wo);
    s.pdf = R;
    s.weight = f4_xyz(m->albedo);
  } else {
    s.wi = -wo; /* straight through: the two refractions cancel */
    s.pdf = 1.0f - R;
    s.transmitted = 1;
    s.weight = f4_xyz(m->spec);
  }
  return s;
}

#endif
