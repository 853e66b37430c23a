/* rf_bsdf_principled.h: Mitsuba 3's `principled` BSDF (Burley 2012 and 2015, as Mitsuba 3.9.1's
 * principled.cpp defines it): a diffuse lobe with retro-reflection, fake subsurface (flatness)
 * and sheen; a GGX specular lobe whose Fresnel blends the dielectric one with Schlick's
 * metallic and tinted terms; a GGX transmission lobe (spec_trans); a GTR1 clearcoat.
 * docs/materials.md gives the model (equations P.1-P.7) and where it differs from Mitsuba.
 *
 * Parameters (the host fills them, src/scene/mitsuba/bsdfs.cpp): albedo = base_color (or its
 * texture), alpha_u, alpha_v from roughness and anisotropic (P.1), ior = eta, lobes =
 * (metallic, spec_trans, spec_tint, sheen), lobes2 = (sheen_tint, clearcoat, clearcoat_gloss,
 * flatness), spec = (the sampling rates of the diffuse, main specular and clearcoat lobes,
 * roughness). Seen from below only with spec_trans > 0 (then its frame keeps the mesh's front
 * side, as a dielectric's). Conventions: rf_bsdf_common.h (wo is Mitsuba's si.wi).
 */
#ifndef RF_BSDF_PRINCIPLED_H
#define RF_BSDF_PRINCIPLED_H
#include "rf_bsdf_common.h"

RF_FN uint principled_flags(const RfMaterial* m) {
  uint f = RF_BSDF_SMOOTH;
  if (m->lobes.y > 0.0f || m->lobe_textures[1] >= 0)
    f |= RF_BSDF_TRANSMISSION | RF_BSDF_TWO_SIDED | RF_BSDF_ORIENTED; /* spec_trans */
  int textured = m->roughness_texture >= 0 || m->anisotropic_texture >= 0;
  for (int i = 0; i < 8; ++i) textured = textured || m->lobe_textures[i] >= 0;
  return textured ? f | RF_BSDF_NEEDS_UV : f;
}

/* (P.1) The GGX alphas of roughness r and anisotropic A (A given, even as 0, takes the
   anisotropic mapping, as Mitsuba's; with A = 0 both give max(0.001, r^2)). */
RF_FN float2 principled_alphas(float roughness, float anisotropic) {
  float r2 = roughness * roughness;
  float s = sqrt(1.0f - 0.9f * anisotropic);
  return make_float2(maxf(0.001f, r2 / s), maxf(0.001f, r2 * s));
}

/* The parameters at a surface point: each textured one the luminance of its texture there,
   clamped to [0, 1] (Mitsuba's eval_1), and the alphas again where roughness or anisotropic
   are textured. Called by material_at() (rf_pt.h) with the texture lookups done there. */
RF_FN RfMaterial principled_at(RfMaterial m, float roughness, float anisotropic) {
  if (m.roughness_texture >= 0 || m.anisotropic_texture >= 0) {
    float2 a = principled_alphas(roughness, anisotropic);
    m.alpha_u = a.x;
    m.alpha_v = a.y;
    m.spec.w = roughness;
    m.k.x = anisotropic; /* principledthin's transmission alphas read both */
  }
  return m;
}

RF_FN float principled_schlick_weight(float c) {
  float m = clamp(1.0f - c, 0.0f, 1.0f);
  return (m * m) * (m * m) * m;
}

/* (P.3) Schlick's Fresnel r0 + (1 - r0) w: w from the incident cosine where light enters the
   denser medium, from the transmitted one where it leaves it. */
RF_FN float3 principled_schlick(float3 r0, float cos_i, float eta) {
  float eta_it = cos_i >= 0.0f ? eta : 1.0f / eta;
  float eta_ti = 1.0f / eta_it;
  float ct = sqrt(maxf(0.0f, 1.0f - (1.0f - cos_i * cos_i) * eta_ti * eta_ti));
  float w = eta_it > 1.0f ? principled_schlick_weight(fabs(cos_i)) : principled_schlick_weight(ct);
  return r0 + (f3_splat(1.0f) - r0) * w;
}

/* (P.4) The main specular lobe's Fresnel: the dielectric F_d, less the metallic and tinted
   shares, which follow Schlick; from the back only the dielectric, weighted by the
   transmission lobe's share (bsdf). */
RF_FN float3 principled_fresnel(const RfMaterial* m, float F_d, float cos_i, int front, float bsdf) {
  float metallic = m->lobes.x, spec_tint = m->lobes.z;
  if (!front) return f3_splat(bsdf * F_d);
  float3 base = f4_xyz(m->albedo);
  float3 fs = f3_splat(0.0f);
  if (metallic > 0.0f) fs = principled_schlick(base, cos_i, m->ior) * metallic;
  if (spec_tint > 0.0f) {
    float lum = luminance(base);
    float3 tint = lum > 0.0f ? base * (1.0f / lum) : f3_splat(1.0f);
    float eta_it = cos_i >= 0.0f ? m->ior : 1.0f / m->ior;
    float r0 = sqr((eta_it - 1.0f) / (eta_it + 1.0f));
    fs = fs + principled_schlick(tint * r0, cos_i, m->ior) * ((1.0f - metallic) * spec_tint);
  }
  return f3_splat((1.0f - metallic) * (1.0f - spec_tint) * F_d) + fs;
}

/* GTR1 (Burley's "generalized Trowbridge-Reitz", gamma 1) for the clearcoat, alpha in (0, 1). */
RF_FN float principled_gtr1_d(float a, float3 h) {
  float a2 = a * a;
  float r = (a2 - 1.0f) / (RF_PI * log(a2) * (1.0f + (a2 - 1.0f) * h.z * h.z));
  return r * h.z > 1e-20f ? r : 0.0f;
}
RF_FN float principled_gtr1_pdf(float a, float3 h) { return h.z < 0.0f ? 0.0f : h.z * principled_gtr1_d(a, h); }
RF_FN float3 principled_gtr1_sample(float a, float u1, float u2) {
  float a2 = a * a;
  float c2 = (1.0f - pow(a2, 1.0f - u2)) / (1.0f - a2);
  float st = sqrt(maxf(0.0f, 1.0f - c2)), c;
  float s = sincos_f(2.0f * RF_PI * u1, &c);
  return make_float3(c * st, s * st, sqrt(maxf(0.0f, c2)));
}
/* The clearcoat's Smith term, GGX of a fixed alpha (0.25, Mitsuba's). */
RF_FN float principled_smith_g1(float3 v, float3 h, float a) {
  if (dot(v, h) * v.z <= 0.0f) return 0.0f;
  if (v.z == 1.0f) return 1.0f;
  float c2 = v.z * v.z;
  return 2.0f / (1.0f + sqrt(1.0f + a * a * (1.0f - c2) / c2));
}
RF_FN float principled_clearcoat_alpha(const RfMaterial* m) { return 0.1f + (0.001f - 0.1f) * m->lobes2.z; }

/* Whether facet h (upper hemisphere) faces both directions as reflection (or refraction)
   from the side of wo needs (Mitsuba's mac_mic_compatibility). */
RF_FN int principled_facet_ok(float3 h, float3 wo, float3 wi, int reflection) {
  float3 hs = wo.z >= 0.0f ? h : -h;
  return dot(wo, hs) > 0.0f && (reflection ? dot(wi, hs) > 0.0f : dot(wi, hs) < 0.0f);
}

/* The half vector of (wo, wi) in the upper hemisphere; eta_path the ior ratio across the
   surface as wo's side sees it. */
RF_FN float3 principled_half(float3 wo, float3 wi, float eta_path) {
  float3 h = f3_normalize(wo.z * wi.z > 0.0f ? wo + wi : wo + wi * eta_path);
  return h.z < 0.0f ? -h : h;
}

RF_FN RfMicrofacet principled_microfacet(const RfMaterial* m) {
  return microfacet_make(RF_DIST_GGX, m->alpha_u, m->alpha_v);
}

/* (P.6) The lobe probabilities: diffuse, clearcoat, then the specular lobes split by the
   facet's Fresnel F. The diffuse and clearcoat shares do not depend on F (it cancels in the
   normalization), so sample() can choose them before it samples a facet. */
typedef struct {
  float diffuse, clearcoat, reflect, transmit;
} RfPrincipledLobes;
RF_FN RfPrincipledLobes principled_lobes(const RfMaterial* m, int front, float F) {
  float metallic = m->lobes.x, st = m->lobes.y, clearcoat = m->lobes2.y;
  float brdf = (1.0f - metallic) * (1.0f - st), bsdf = (1.0f - metallic) * st;
  RfPrincipledLobes p;
  if (front) {
    p.diffuse = brdf * m->spec.x;
    p.clearcoat = clearcoat > 0.0f ? 0.25f * clearcoat * m->spec.z : 0.0f;
    p.reflect = m->spec.y * (1.0f - bsdf * (1.0f - F));
    p.transmit = st > 0.0f ? m->spec.y * bsdf * (1.0f - F) : 0.0f;
  } else {
    p.diffuse = p.clearcoat = 0.0f;
    p.reflect = F;
    p.transmit = st > 0.0f ? 1.0f - F : 0.0f;
  }
  float total = p.diffuse + p.clearcoat + p.reflect + p.transmit;
  float k = total > 0.0f ? 1.0f / total : 0.0f;
  p.diffuse *= k, p.clearcoat *= k, p.reflect *= k, p.transmit *= k;
  return p;
}

/* (P.5) f * |cos wi|: the lobes' sum, each active where Mitsuba's masks allow it. */
RF_FN float3 principled_eval(const RfMaterial* m, float3 wo, float3 wi, int mode) {
  float ci = wo.z, co = wi.z;
  if (ci == 0.0f || co == 0.0f) return f3_splat(0.0f);
  float metallic = m->lobes.x, st = m->lobes.y, sheen = m->lobes.w;
  float sheen_tint = m->lobes2.x, clearcoat = m->lobes2.y, flatness = m->lobes2.w;
  float brdf = (1.0f - metallic) * (1.0f - st), bsdf = (1.0f - metallic) * st;
  float3 base = f4_xyz(m->albedo);
  int reflect = ci * co > 0.0f, front = ci > 0.0f;
  float eta_path = front ? m->ior : 1.0f / m->ior;
  float3 h = principled_half(wo, wi, eta_path);
  float cos_t;
  float F = fresnel_dielectric(dot(wo, h), m->ior, &cos_t);
  RfMicrofacet md = principled_microfacet(m);
  float D = microfacet_d(md, h), G = microfacet_g(md, wo, wi, h);
  float3 v = f3_splat(0.0f);
  if (reflect && principled_facet_ok(h, wo, wi, 1) && F > 0.0f)
    v = v + principled_fresnel(m, F, dot(wo, h), front, bsdf) * (D * G / (4.0f * fabs(ci)));
  if (!reflect && st > 0.0f && bsdf > 0.0f && principled_facet_ok(h, wo, wi, 0) && F < 1.0f) {
    /* radiance is compressed by (1 / eta_path)^2 crossing into the denser side (Veach 5.2) */
    float scale = mode == RF_RADIANCE ? 1.0f / (eta_path * eta_path) : 1.0f;
    float dwo = dot(wo, h), dwi = dot(wi, h), den = dwo + eta_path * dwi;
    float t = fabs(scale * (1.0f - F) * D * G * eta_path * eta_path * dwo * dwi / (ci * den * den));
    v = v + make_float3(sqrt(base.x), sqrt(base.y), sqrt(base.z)) * (bsdf * t);
  }
  if (reflect && front && clearcoat > 0.0f && principled_facet_ok(h, wo, wi, 1)) {
    /* as Mitsuba: no 1 / (4 cos cos) (docs/materials.md, P.5) */
    float Fcc = principled_schlick(f3_splat(0.04f), dot(wo, h), m->ior).x;
    float Dcc = principled_gtr1_d(principled_clearcoat_alpha(m), h);
    float Gcc = principled_smith_g1(wo, h, 0.25f) * principled_smith_g1(wi, h, 0.25f);
    v = v + f3_splat(0.25f * clearcoat * Fcc * Dcc * Gcc * fabs(co));
  }
  if (reflect && front && brdf > 0.0f) { /* sheen too: Mitsuba's scalar variants nest it here */
    float Fo = principled_schlick_weight(fabs(co)), Fi = principled_schlick_weight(fabs(ci));
    float cd = dot(h, wi);
    {
      float Rr = 2.0f * m->spec.w * cd * cd; /* spec.w: roughness */
      float f = (1.0f - 0.5f * Fi) * (1.0f - 0.5f * Fo) + Rr * (Fo + Fi + Fo * Fi * (Rr - 1.0f));
      if (flatness > 0.0f) {
        float fss90 = 0.5f * Rr;
        float fss = (1.0f + (fss90 - 1.0f) * Fo) * (1.0f + (fss90 - 1.0f) * Fi);
        float f_ss = 1.25f * (fss * (1.0f / (fabs(co) + fabs(ci)) - 0.5f) + 0.5f);
        f = f + (f_ss - f) * flatness;
      }
      v = v + base * (brdf * fabs(co) * RF_INV_PI * f);
    }
    if (sheen > 0.0f && metallic < 1.0f) {
      float3 tint = f3_splat(1.0f);
      if (sheen_tint > 0.0f) {
        float lum = luminance(base);
        float3 c = lum > 0.0f ? base * (1.0f / lum) : f3_splat(1.0f);
        tint = f3_splat(1.0f) + (c - f3_splat(1.0f)) * sheen_tint;
      }
      v = v + tint * (sheen * (1.0f - metallic) * principled_schlick_weight(fabs(cd)) * fabs(co));
    }
  }
  return v;
}

/* (P.7) The density of principled_sample() choosing wi: the lobes' mixture. */
RF_FN float principled_pdf(const RfMaterial* m, float3 wo, float3 wi) {
  float ci = wo.z, co = wi.z;
  if (ci == 0.0f || co == 0.0f) return 0.0f;
  int reflect = ci * co > 0.0f, front = ci > 0.0f;
  float st = m->lobes.y;
  float eta_path = front ? m->ior : 1.0f / m->ior;
  float3 h = principled_half(wo, wi, eta_path);
  RfPrincipledLobes p = principled_lobes(m, front, fresnel_r(dot(wo, h), m->ior));
  float dwo = dot(wo, h), dwi = dot(wi, h);
  /* |dh / dwi| */
  float jac = reflect ? fabs(1.0f / (4.0f * dwi)) : fabs(eta_path * eta_path * dwi / sqr(dwo + eta_path * dwi));
  float3 v = front ? wo : -wo;
  float pdf = 0.0f;
  if (reflect && principled_facet_ok(h, wo, wi, 1)) {
    pdf += p.reflect * microfacet_pdf(principled_microfacet(m), v, h) * jac;
    if (p.clearcoat > 0.0f) pdf += p.clearcoat * principled_gtr1_pdf(principled_clearcoat_alpha(m), h) * jac;
  }
  if (reflect && front) pdf += p.diffuse * pdf_cosine_hemisphere(co);
  if (!reflect && st > 0.0f && principled_facet_ok(h, wo, wi, 0))
    pdf += p.transmit * microfacet_pdf(principled_microfacet(m), v, h) * jac;
  return pdf;
}

RF_FN RfBsdfSample principled_sample(const RfMaterial* m, float3 wo, float u_lobe, float u1, float u2, int mode) {
  RfBsdfSample s = bsdf_sample_none();
  float ci = wo.z;
  int front = ci > 0.0f;
  float st = m->lobes.y;
  if (ci == 0.0f || (!front && !(st > 0.0f && m->lobes.x < 1.0f))) return s;
  RfPrincipledLobes p = principled_lobes(m, front, 0.0f); /* the diffuse and clearcoat shares */
  if (u_lobe < p.diffuse) {
    s.wi = sample_cosine_hemisphere(u1, u2);
  } else if (u_lobe < p.diffuse + p.clearcoat) {
    float3 h = principled_gtr1_sample(principled_clearcoat_alpha(m), u1, u2);
    s.wi = h * (2.0f * dot(wo, h)) - wo;
    if (!principled_facet_ok(h, wo, s.wi, 1) || s.wi.z * ci <= 0.0f) return s;
  } else {
    /* a facet for the main specular lobes, then reflection or refraction by its Fresnel */
    float3 h = microfacet_sample(principled_microfacet(m), front ? wo : -wo, u1, u2);
    float c = dot(wo, h), cos_t;
    float F = fresnel_dielectric(c, m->ior, &cos_t);
    RfPrincipledLobes q = principled_lobes(m, front, F);
    float u = (u_lobe - p.diffuse - p.clearcoat) / maxf(1e-12f, 1.0f - p.diffuse - p.clearcoat);
    if (u * (q.reflect + q.transmit) < q.reflect) {
      s.wi = h * (2.0f * c) - wo;
      if (!principled_facet_ok(h, wo, s.wi, 1) || s.wi.z * ci <= 0.0f) return s;
    } else {
      s.wi = refract_facet(wo, h, c, cos_t, m->ior);
      if (!principled_facet_ok(h, wo, s.wi, 0) || s.wi.z * ci >= 0.0f) return s;
      s.transmitted = 1;
    }
  }
  s.pdf = principled_pdf(m, wo, s.wi);
  if (s.pdf > 0.0f)
    s.weight = principled_eval(m, wo, s.wi, mode) * (1.0f / s.pdf);
  else
    s.pdf = 0.0f;
  return s;
}

#endif
