/* rf_bsdf_common.h: what every BSDF header shares: the sample record, the transport mode,
 * and the interface optics (Fresnel, refraction, reflection about a microfacet).
 *
 * Conventions of every BSDF (rf_bsdf.h dispatches to them): directions are in the local
 * shading frame (normal = +z), both pointing away from the surface. eval() returns
 * f * |cos(theta_i)|; pdf() is per solid angle; sample() returns the weight f * |cos| / pdf.
 * Delta lobes are only reachable by sample(): eval and pdf leave them out, the sample says
 * `is_delta`, and the BSDF's delta_lobe_prob() gives the probability MIS uses in their place.
 * `mode` is the quantity the path carries (RF_RADIANCE or RF_IMPORTANCE): only refraction
 * differs, radiance is scaled by (eta_wo / eta_wi)^2 and importance is not (Veach 5.2).
 */
#ifndef RF_BSDF_COMMON_H
#define RF_BSDF_COMMON_H
#include "rf_microfacet.h"
#include "rf_sampling.h"
#include "rf_types.h"

#define RF_RADIANCE 0
#define RF_IMPORTANCE 1

typedef struct {
  float3 wi;
  float3 weight; /* f * |cos| / pdf */
  float pdf;
  int is_delta;
  int transmitted;
  int null_lobe; /* passed straight through an opacity mask (rf_bsdf.h) */
} RfBsdfSample;

RF_FN RfBsdfSample bsdf_sample_none(void) {
  RfBsdfSample s;
  s.wi = make_float3(0.0f, 0.0f, 1.0f);
  s.weight = f3_splat(0.0f);
  s.pdf = 0.0f;
  s.is_delta = 0;
  s.transmitted = 0;
  s.null_lobe = 0;
  return s;
}

/* Unpolarized Fresnel reflectance of a dielectric interface; eta = ior inside / outside.
   cos_i > 0: arriving from outside. Returns cos_t (>= 0) through the pointer; 1 = total
   internal reflection. */
RF_FN float fresnel_dielectric(float cos_i, float eta, float* cos_t_out) {
  float e = cos_i >= 0.0f ? eta : 1.0f / eta;
  float ci = fabs(cos_i);
  float sin_t2 = (1.0f - ci * ci) / (e * e);
  if (sin_t2 >= 1.0f) {
    *cos_t_out = 0.0f;
    return 1.0f;
  }
  float ct = sqrt(fmax(0.0f, 1.0f - sin_t2));
  float rs = (ci - e * ct) / (ci + e * ct);
  float rp = (e * ci - ct) / (e * ci + ct);
  *cos_t_out = ct;
  return 0.5f * (rs * rs + rp * rp);
}
RF_FN float fresnel_r(float cos_i, float eta) {
  float ct;
  return fresnel_dielectric(cos_i, eta, &ct);
}

/* wo refracted through a (micro)facet of normal h (upper hemisphere), ci = wo.h, cos_t the
   transmitted cosine from fresnel_dielectric(ci, ior, ...); eta = ior inside / outside. */
RF_FN float3 refract_facet(float3 wo, float3 h, float ci, float cos_t, float ior) {
  float eta_ti = ci > 0.0f ? 1.0f / ior : ior;
  float ct = ci > 0.0f ? -cos_t : cos_t;
  return f3_normalize(h * (ci * eta_ti + ct) - wo * eta_ti);
}

RF_FN float3 reflect_z(float3 w) { return make_float3(-w.x, -w.y, w.z); }

RF_FN RfMicrofacet material_microfacet(const RfMaterial* m) {
  return microfacet_make(m->distribution, m->alpha_u, m->alpha_v);
}

/* Reflection off one microfacet lobe: D G / (4 cos_o) (rough conductor and rough plastic). */
RF_FN float microfacet_reflection(RfMicrofacet md, float3 wo, float3 wi, float3* h_out) {
  float3 h = f3_normalize(wo + wi);
  *h_out = h;
  return microfacet_d(md, h) * microfacet_g(md, wo, wi, h) / (4.0f * wo.z);
}
RF_FN float microfacet_reflection_pdf(RfMicrofacet md, float3 wo, float3 wi) {
  float3 h = f3_normalize(wo + wi);
  float c = dot(wi, h);
  return c > 0.0f ? microfacet_pdf(md, wo, h) / (4.0f * c) : 0.0f;
}

#endif
