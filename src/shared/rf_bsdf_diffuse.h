/* rf_bsdf_diffuse.h: Lambertian reflection (Mitsuba's `diffuse`), cosine-sampled.
 * Conventions: rf_bsdf_common.h. */
#ifndef RF_BSDF_DIFFUSE_H
#define RF_BSDF_DIFFUSE_H
#include "rf_bsdf_common.h"

RF_FN uint diffuse_flags(void) { return RF_BSDF_SMOOTH; }

RF_FN float3 diffuse_eval(const RfMaterial* m, float3 wo, float3 wi) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return f3_splat(0.0f);
  return f4_xyz(m->albedo) * (RF_INV_PI * wi.z);
}

RF_FN float diffuse_pdf(float3 wo, float3 wi) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  return pdf_cosine_hemisphere(wi.z);
}

RF_FN RfBsdfSample diffuse_sample(const RfMaterial* m, float3 wo, float u1, float u2) {
  RfBsdfSample s = bsdf_sample_none();
  if (wo.z <= 0.0f) return s;
  s.wi = sample_cosine_hemisphere(u1, u2);
  s.pdf = pdf_cosine_hemisphere(s.wi.z);
  if (s.pdf > 0.0f) s.weight = f4_xyz(m->albedo); /* (albedo/pi * cos) / (cos/pi) */
  return s;
}

#endif
