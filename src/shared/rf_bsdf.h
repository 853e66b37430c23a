/* rf_bsdf.h: the materials, one tagged type and one switch per operation (STYLE 4).
 *
 * Directions are in the local shading frame (normal = +z), both pointing away from the
 * surface. eval() returns f * |cos(theta_i)|; pdf() is per solid angle; sample() returns
 * the weight f * |cos| / pdf. Delta lobes (mirror, glass) are only reachable by sample():
 * their eval and pdf are zero and `is_delta` tells the integrator to skip MIS.
 */
#ifndef RF_BSDF_H
#define RF_BSDF_H
#include "rf_microfacet.h"
#include "rf_sampling.h"
#include "rf_types.h"

typedef struct {
  float3 wi;
  float3 weight; /* f * |cos| / pdf */
  float pdf;
  int is_delta;
  int transmitted;
} RfBsdfSample;

RF_FN int bsdf_is_delta(int type) { return type == RF_MAT_MIRROR || type == RF_MAT_GLASS; }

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

/* Probability of the lobe a delta BSDF follows from wo to wi, which MIS uses in place of a
   density (both directions of a delta vertex share it: Fresnel is symmetric). 1 otherwise. */
RF_FN float bsdf_delta_lobe_prob(RfMaterial m, float3 wo, float3 wi) {
  if (m.type != RF_MAT_GLASS) return 1.0f;
  float cos_t;
  float F = fresnel_dielectric(wo.z, m.ior, &cos_t);
  return wo.z * wi.z > 0.0f ? F : 1.0f - F;
}

/* The rough conductor's f * cos(wi) for both directions above the surface. */
RF_FN float3 rough_conductor_eval(RfMaterial m, float3 wo, float3 wi) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return f3_splat(0.0f);
  float3 h = f3_normalize(wo + wi);
  float c = dot(wi, h);
  float dg = ggx_d(h, m.alpha) * ggx_g1(wo, h, m.alpha) * ggx_g1(wi, h, m.alpha) / (4.0f * wo.z);
  float3 F = make_float3(fresnel_conductor(c, m.eta.x, m.k.x), fresnel_conductor(c, m.eta.y, m.k.y),
                         fresnel_conductor(c, m.eta.z, m.k.z));
  return F * f4_xyz(m.albedo) * dg;
}
RF_FN float rough_conductor_pdf(RfMaterial m, float3 wo, float3 wi) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  float3 h = f3_normalize(wo + wi);
  return ggx_pdf_visible(wo, h, m.alpha) / (4.0f * dot(wi, h));
}

RF_FN float3 bsdf_eval(RfMaterial m, float3 wo, float3 wi) {
  if (m.type == RF_MAT_ROUGH_CONDUCTOR) return rough_conductor_eval(m, wo, wi);
  if (m.type == RF_MAT_DIFFUSE) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return f3_splat(0.0f);
    return f4_xyz(m.albedo) * (RF_INV_PI * wi.z);
  }
  return f3_splat(0.0f);
}

RF_FN float bsdf_pdf(RfMaterial m, float3 wo, float3 wi) {
  if (m.type == RF_MAT_ROUGH_CONDUCTOR) return rough_conductor_pdf(m, wo, wi);
  if (m.type == RF_MAT_DIFFUSE) {
    if (wo.z <= 0.0f) return 0.0f;
    return pdf_cosine_hemisphere(wi.z);
  }
  return 0.0f;
}

/* Which quantity a path carries: radiance (camera paths) or importance (light paths). Only
   refraction differs: radiance is scaled by (eta_wo / eta_wi)^2, importance is not (Veach 5.2). */
#define RF_RADIANCE 0
#define RF_IMPORTANCE 1

/* u_lobe chooses reflection or transmission (glass); (u1, u2) the direction. */
RF_FN RfBsdfSample bsdf_sample(RfMaterial m, float3 wo, float u_lobe, float u1, float u2, int mode) {
  RfBsdfSample s;
  s.wi = make_float3(0.0f, 0.0f, 1.0f);
  s.weight = f3_splat(0.0f);
  s.pdf = 0.0f;
  s.is_delta = 0;
  s.transmitted = 0;
  switch (m.type) {
    case RF_MAT_DIFFUSE: {
      if (wo.z <= 0.0f) break;
      s.wi = sample_cosine_hemisphere(u1, u2);
      s.pdf = pdf_cosine_hemisphere(s.wi.z);
      if (s.pdf > 0.0f) s.weight = f4_xyz(m.albedo); /* (albedo/pi * cos) / (cos/pi) */
      break;
    }
    case RF_MAT_ROUGH_CONDUCTOR: {
      if (wo.z <= 0.0f) break;
      float3 h = ggx_sample_visible(wo, m.alpha, u1, u2);
      s.wi = h * (2.0f * dot(wo, h)) - wo;
      if (s.wi.z <= 0.0f) break;
      s.pdf = rough_conductor_pdf(m, wo, s.wi);
      if (s.pdf > 0.0f) s.weight = rough_conductor_eval(m, wo, s.wi) * (1.0f / s.pdf);
      break;
    }
    case RF_MAT_MIRROR: {
      s.wi = make_float3(-wo.x, -wo.y, wo.z);
      s.pdf = 1.0f;
      s.is_delta = 1;
      s.weight = wo.z != 0.0f ? f4_xyz(m.albedo) : f3_splat(0.0f);
      break;
    }
    case RF_MAT_GLASS: {
      float cos_t;
      float F = fresnel_dielectric(wo.z, m.ior, &cos_t);
      s.is_delta = 1;
      if (u_lobe < F) {
        s.wi = make_float3(-wo.x, -wo.y, wo.z);
        s.pdf = F;
        s.weight = f4_xyz(m.albedo);
      } else {
        /* refraction: eta_rel is the ratio of the ior on the side of wi to that of wo */
        float eta_rel = wo.z > 0.0f ? m.ior : 1.0f / m.ior;
        float inv = 1.0f / eta_rel;
        s.wi = make_float3(-wo.x * inv, -wo.y * inv, wo.z > 0.0f ? -cos_t : cos_t);
        s.pdf = 1.0f - F;
        s.transmitted = 1;
        /* radiance is scaled by (eta_wo / eta_wi)^2 across the interface (Veach 5.2) */
        s.weight = mode == RF_RADIANCE ? f4_xyz(m.albedo) * (inv * inv) : f4_xyz(m.albedo);
      }
      break;
    }
    default:
      break;
  }
  return s;
}

#endif
