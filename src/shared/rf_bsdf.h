/* rf_bsdf.h: the materials, one tagged type and one switch per operation (STYLE 4).
 *
 * Directions are in the local shading frame (normal = +z), both pointing away from the
 * surface. eval() returns f * |cos(theta_i)|; pdf() is per solid angle; sample() returns
 * the weight f * |cos| / pdf. Delta lobes (smooth conductor and dielectrics, the coating of
 * plastic) are only reachable by sample(): eval and pdf leave them out, the sample says
 * `is_delta`, and bsdf_delta_lobe_prob() gives the probability MIS uses in their place.
 *
 * `data` is the scene's float data (rough plastic reads its transmittance table there).
 * `mode` is the quantity the path carries (RF_RADIANCE or RF_IMPORTANCE): only refraction
 * differs, radiance is scaled by (eta_wo / eta_wi)^2 and importance is not (Veach 5.2).
 *
 * Formulas as Mitsuba 3's plugins of the same names (docs/materials.md): Walter et al. 2007
 * for the rough dielectric, a dielectric coat over a diffuse base for the plastics.
 */
#ifndef RF_BSDF_H
#define RF_BSDF_H
#include "rf_microfacet.h"
#include "rf_sampling.h"
#include "rf_types.h"

#define RF_RADIANCE 0
#define RF_IMPORTANCE 1
#define RF_ROUGH_TABLE_SIZE 64 /* rough plastic: external transmittance at cos = i / 63 */

typedef struct {
  float3 wi;
  float3 weight; /* f * |cos| / pdf */
  float pdf;
  int is_delta;
  int transmitted;
} RfBsdfSample;

/* Every lobe is a delta: no next-event estimation, no connection. */
RF_FN int bsdf_is_delta(int type) {
  return type == RF_MAT_MIRROR || type == RF_MAT_GLASS || type == RF_MAT_THIN_DIELECTRIC;
}
/* A non-delta lobe that crosses the surface: lights and the camera behind it can be connected. */
RF_FN int bsdf_has_glossy_transmission(int type) { return type == RF_MAT_ROUGH_DIELECTRIC; }
/* Dielectrics are seen from both sides and know which side is inside. */
RF_FN int bsdf_is_dielectric(int type) { return type == RF_MAT_GLASS || type == RF_MAT_ROUGH_DIELECTRIC; }
RF_FN int bsdf_is_two_sided(RfMaterial m) {
  return m.two_sided || bsdf_is_dielectric(m.type) || m.type == RF_MAT_THIN_DIELECTRIC;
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

RF_FN RfMicrofacet material_microfacet(RfMaterial m) { return microfacet_make(m.distribution, m.alpha_u, m.alpha_v); }

/* Thin dielectric: reflectance including the inter-reflections inside the sheet. */
RF_FN float thin_reflectance(float cos_i, float eta) {
  float R = fresnel_r(fabs(cos_i), eta);
  if (R < 1.0f) R += (1.0f - R) * (1.0f - R) * R / (1.0f - R * R);
  return R;
}

/* Plastics: the probability of sampling the specular lobe from wo (cos_o > 0), from the
   Fresnel (smooth) or rough (table) reflectance and the specular sampling weight. */
RF_FN float rough_transmittance(RF_GLOBAL const float* data, int table, float c) {
  float x = clamp(c, 0.0f, 1.0f) * (float)(RF_ROUGH_TABLE_SIZE - 1);
  int i = (int)x;
  if (i > RF_ROUGH_TABLE_SIZE - 2) i = RF_ROUGH_TABLE_SIZE - 2;
  float t = x - (float)i;
  return data[table + i] * (1.0f - t) + data[table + i + 1] * t;
}
RF_FN float plastic_spec_prob(RfMaterial m, RF_GLOBAL const float* data, float cos_o) {
  float r = m.type == RF_MAT_PLASTIC ? fresnel_r(cos_o, m.ior) : 1.0f - rough_transmittance(data, m.table, cos_o);
  float ps = r * m.spec.w, pd = (1.0f - r) * (1.0f - m.spec.w);
  return ps + pd > 0.0f ? ps / (ps + pd) : 0.0f;
}
/* The diffuse base of the plastics, seen through the interface (f * cos wi, without the
   interface transmittances). */
RF_FN float3 plastic_base(RfMaterial m, float cos_wi) {
  float3 a = f4_xyz(m.albedo);
  float3 den = m.nonlinear ? f3_splat(1.0f) - a * m.fdr_int : f3_splat(1.0f - m.fdr_int);
  return a / den * (cos_wi * RF_INV_PI / (m.ior * m.ior));
}

/* Probability of the delta lobe a sample from wo to wi followed, which MIS uses in place of
   a density (both directions of a delta vertex share it). 1 for single-lobe deltas. */
RF_FN float bsdf_delta_lobe_prob(RfMaterial m, RF_GLOBAL const float* data, float3 wo, float3 wi) {
  if (m.type == RF_MAT_GLASS) {
    float F = fresnel_r(wo.z, m.ior);
    return wo.z * wi.z > 0.0f ? F : 1.0f - F;
  }
  if (m.type == RF_MAT_THIN_DIELECTRIC) {
    float R = thin_reflectance(wo.z, m.ior);
    return wo.z * wi.z > 0.0f ? R : 1.0f - R;
  }
  if (m.type == RF_MAT_PLASTIC) return plastic_spec_prob(m, data, fabs(wo.z));
  return 1.0f;
}

/* ---- rough dielectric (Walter et al. 2007, Mitsuba's roughdielectric) ---- */

/* The half vector of (wo, wi), in the upper hemisphere; eta_out the relative ior. */
RF_FN float3 rough_dielectric_half(RfMaterial m, float3 wo, float3 wi, float* eta_out) {
  int reflect = wo.z * wi.z > 0.0f;
  float eta = wo.z > 0.0f ? m.ior : 1.0f / m.ior;
  *eta_out = eta;
  float3 h = f3_normalize(reflect ? wo + wi : wo + wi * eta);
  return h.z < 0.0f ? -h : h;
}

RF_FN float3 rough_dielectric_eval(RfMaterial m, float3 wo, float3 wi, int mode) {
  if (wo.z == 0.0f || wi.z == 0.0f) return f3_splat(0.0f);
  RfMicrofacet md = material_microfacet(m);
  float eta;
  float3 h = rough_dielectric_half(m, wo, wi, &eta);
  float D = microfacet_d(md, h);
  float G = microfacet_g(md, wo, wi, h);
  float F = fresnel_r(dot(wo, h), m.ior);
  if (wo.z * wi.z > 0.0f) return f4_xyz(m.albedo) * (F * D * G / (4.0f * fabs(wo.z)));
  float dwo = dot(wo, h), dwi = dot(wi, h);
  float den = dwo + eta * dwi;
  float scale = mode == RF_RADIANCE ? 1.0f / (eta * eta) : 1.0f;
  float v = fabs((1.0f - F) * D * G * eta * eta * dwo * dwi / (wo.z * den * den)) * scale;
  return f4_xyz(m.spec) * v;
}

RF_FN float rough_dielectric_pdf(RfMaterial m, float3 wo, float3 wi) {
  if (wo.z == 0.0f || wi.z == 0.0f) return 0.0f;
  RfMicrofacet md = material_microfacet(m);
  float eta;
  float3 h = rough_dielectric_half(m, wo, wi, &eta);
  float F = fresnel_r(dot(wo, h), m.ior);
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

/* ---- conductors and plastics ---- */

RF_FN float3 conductor_fresnel(RfMaterial m, float c) {
  return make_float3(fresnel_conductor(c, m.eta.x, m.k.x), fresnel_conductor(c, m.eta.y, m.k.y),
                     fresnel_conductor(c, m.eta.z, m.k.z));
}

/* Reflection off one microfacet lobe: D G / (4 cos_o) (conductor and rough plastic). */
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

RF_FN float3 bsdf_eval(RfMaterial m, RF_GLOBAL const float* data, float3 wo, float3 wi, int mode) {
  if (m.type == RF_MAT_ROUGH_DIELECTRIC) return rough_dielectric_eval(m, wo, wi, mode);
  if (wo.z <= 0.0f || wi.z <= 0.0f) return f3_splat(0.0f);
  switch (m.type) {
    case RF_MAT_DIFFUSE:
      return f4_xyz(m.albedo) * (RF_INV_PI * wi.z);
    case RF_MAT_ROUGH_CONDUCTOR: {
      float3 h;
      float dg = microfacet_reflection(material_microfacet(m), wo, wi, &h);
      return conductor_fresnel(m, dot(wi, h)) * f4_xyz(m.albedo) * dg;
    }
    case RF_MAT_PLASTIC: {
      float t = (1.0f - fresnel_r(wo.z, m.ior)) * (1.0f - fresnel_r(wi.z, m.ior));
      return plastic_base(m, wi.z) * t;
    }
    case RF_MAT_ROUGH_PLASTIC: {
      float3 h;
      float dg = microfacet_reflection(material_microfacet(m), wo, wi, &h);
      float3 spec = f4_xyz(m.spec) * (fresnel_r(dot(wo, h), m.ior) * dg);
      float t = rough_transmittance(data, m.table, wo.z) * rough_transmittance(data, m.table, wi.z);
      return spec + plastic_base(m, wi.z) * t;
    }
    default:
      return f3_splat(0.0f);
  }
}

RF_FN float bsdf_pdf(RfMaterial m, RF_GLOBAL const float* data, float3 wo, float3 wi) {
  if (m.type == RF_MAT_ROUGH_DIELECTRIC) return rough_dielectric_pdf(m, wo, wi);
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  switch (m.type) {
    case RF_MAT_DIFFUSE:
      return pdf_cosine_hemisphere(wi.z);
    case RF_MAT_ROUGH_CONDUCTOR:
      return microfacet_reflection_pdf(material_microfacet(m), wo, wi);
    case RF_MAT_PLASTIC:
      return (1.0f - plastic_spec_prob(m, data, wo.z)) * pdf_cosine_hemisphere(wi.z);
    case RF_MAT_ROUGH_PLASTIC: {
      float ps = plastic_spec_prob(m, data, wo.z);
      return ps * microfacet_reflection_pdf(material_microfacet(m), wo, wi) + (1.0f - ps) * pdf_cosine_hemisphere(wi.z);
    }
    default:
      return 0.0f;
  }
}

RF_FN float3 reflect_z(float3 w) { return make_float3(-w.x, -w.y, w.z); }

/* u_lobe chooses among lobes (reflection or transmission, coating or base); (u1, u2) the
   direction. */
RF_FN RfBsdfSample bsdf_sample(RfMaterial m, RF_GLOBAL const float* data, float3 wo, float u_lobe, float u1, float u2,
                               int mode) {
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
      float3 h = microfacet_sample(material_microfacet(m), wo, u1, u2);
      s.wi = h * (2.0f * dot(wo, h)) - wo;
      if (s.wi.z <= 0.0f) break;
      s.pdf = bsdf_pdf(m, data, wo, s.wi);
      if (s.pdf > 0.0f) s.weight = bsdf_eval(m, data, wo, s.wi, mode) * (1.0f / s.pdf);
      break;
    }
    case RF_MAT_MIRROR: {
      s.wi = reflect_z(wo);
      s.pdf = 1.0f;
      s.is_delta = 1;
      s.weight = wo.z > 0.0f ? f4_xyz(m.albedo) * conductor_fresnel(m, wo.z) : f3_splat(0.0f);
      break;
    }
    case RF_MAT_GLASS: {
      float cos_t;
      float F = fresnel_dielectric(wo.z, m.ior, &cos_t);
      s.is_delta = 1;
      if (u_lobe < F) {
        s.wi = reflect_z(wo);
        s.pdf = F;
        s.weight = f4_xyz(m.albedo);
      } else {
        /* refraction: eta_rel is the ratio of the ior on the side of wi to that of wo */
        float eta_rel = wo.z > 0.0f ? m.ior : 1.0f / m.ior;
        float inv = 1.0f / eta_rel;
        s.wi = make_float3(-wo.x * inv, -wo.y * inv, wo.z > 0.0f ? -cos_t : cos_t);
        s.pdf = 1.0f - F;
        s.transmitted = 1;
        s.weight = mode == RF_RADIANCE ? f4_xyz(m.spec) * (inv * inv) : f4_xyz(m.spec);
      }
      break;
    }
    case RF_MAT_THIN_DIELECTRIC: {
      float R = thin_reflectance(wo.z, m.ior);
      s.is_delta = 1;
      if (u_lobe < R) {
        s.wi = reflect_z(wo);
        s.pdf = R;
        s.weight = f4_xyz(m.albedo);
      } else {
        s.wi = -wo; /* straight through: the two refractions cancel */
        s.pdf = 1.0f - R;
        s.transmitted = 1;
        s.weight = f4_xyz(m.spec);
      }
      break;
    }
    case RF_MAT_ROUGH_DIELECTRIC: {
      if (wo.z == 0.0f) break;
      float3 v = wo.z > 0.0f ? wo : -wo;
      float3 h = microfacet_sample(material_microfacet(m), v, u1, u2);
      float ci = dot(wo, h);
      float cos_t;
      float F = fresnel_dielectric(ci, m.ior, &cos_t);
      if (u_lobe < F) {
        s.wi = h * (2.0f * ci) - wo;
        if (s.wi.z * wo.z <= 0.0f) break;
      } else {
        s.wi = refract_facet(wo, h, ci, cos_t, m.ior);
        if (s.wi.z * wo.z >= 0.0f) break;
        s.transmitted = 1;
      }
      s.pdf = rough_dielectric_pdf(m, wo, s.wi);
      if (s.pdf > 0.0f) s.weight = rough_dielectric_eval(m, wo, s.wi, mode) * (1.0f / s.pdf);
      break;
    }
    case RF_MAT_PLASTIC: {
      if (wo.z <= 0.0f) break;
      float ps = plastic_spec_prob(m, data, wo.z);
      if (u_lobe < ps) {
        s.wi = reflect_z(wo);
        s.pdf = ps;
        s.is_delta = 1;
        s.weight = f4_xyz(m.spec) * (fresnel_r(wo.z, m.ior) / ps);
      } else {
        s.wi = sample_cosine_hemisphere(u1, u2);
        s.pdf = (1.0f - ps) * pdf_cosine_hemisphere(s.wi.z);
        if (s.pdf > 0.0f) s.weight = bsdf_eval(m, data, wo, s.wi, mode) * (1.0f / s.pdf);
      }
      break;
    }
    case RF_MAT_ROUGH_PLASTIC: {
      if (wo.z <= 0.0f) break;
      float ps = plastic_spec_prob(m, data, wo.z);
      if (u_lobe < ps) {
        float3 h = microfacet_sample(material_microfacet(m), wo, u1, u2);
        s.wi = h * (2.0f * dot(wo, h)) - wo;
        if (s.wi.z <= 0.0f) break;
      } else {
        s.wi = sample_cosine_hemisphere(u1, u2);
      }
      s.pdf = bsdf_pdf(m, data, wo, s.wi);
      if (s.pdf > 0.0f) s.weight = bsdf_eval(m, data, wo, s.wi, mode) * (1.0f / s.pdf);
      break;
    }
    default:
      break;
  }
  return s;
}

#endif
