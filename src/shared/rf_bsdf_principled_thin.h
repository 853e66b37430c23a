/* rf_bsdf_principled_thin.h: Mitsuba 3's `principledthin` BSDF (Burley 2015's thin surface, as
 * Mitsuba 3.9.1's principledthin.cpp defines it): a sheet with no inside. A diffuse lobe with
 * retro-reflection, fake subsurface (flatness) and sheen; a Lambertian transmission lobe
 * (diff_trans); a GGX reflection lobe and a GGX transmission lobe that reflects and turns the
 * direction over, with a roughness scaled by the ior (spec_trans). docs/materials.md, T.1-T.4.
 *
 * Parameters (the host fills them, src/scene/mitsuba/bsdfs.cpp): albedo = base_color (or its
 * texture), alpha_u, alpha_v from roughness and anisotropic (P.1), ior = eta (its texture in
 * lobe_textures[5], principled's clearcoat slot), lobes =
 * (diff_trans in [0, 2], spec_trans, spec_tint, sheen), lobes2 = (sheen_tint, -, -, flatness),
 * spec = (the sampling rates of the diffuse reflection, the specular reflection and the
 * specular transmission, roughness), k = (anisotropic, the diffuse transmission's sampling
 * rate). Symmetric in its sides: the frame faces the arriving direction, as for any two-sided
 * BSDF.
 */
#ifndef RF_BSDF_PRINCIPLED_THIN_H
#define RF_BSDF_PRINCIPLED_THIN_H
#include "rf_bsdf_principled.h"

RF_FN uint principled_thin_flags(const RfMaterial* m) {
  uint f = RF_BSDF_SMOOTH | RF_BSDF_TWO_SIDED;
  if (m->lobes.x > 0.0f || m->lobes.y > 0.0f || m->lobe_textures[0] >= 0 || m->lobe_textures[1] >= 0)
    f |= RF_BSDF_TRANSMISSION; /* diff_trans, spec_trans */
  int textured = m->roughness_texture >= 0 || m->anisotropic_texture >= 0;
  for (int i = 0; i < 8; ++i) textured = textured || m->lobe_textures[i] >= 0;
  return textured ? f | RF_BSDF_NEEDS_UV : f;
}

/* (T.1) The transmission lobe's GGX: the roughness scaled by 0.65 eta - 0.35 (Burley 2015,
   figure 15), the anisotropic mapping of (P.1). */
RF_FN RfMicrofacet principled_thin_transmission(const RfMaterial* m) {
  float2 a = principled_alphas((0.65f * m->ior - 0.35f) * m->spec.w, m->k.x);
  return microfacet_make(RF_DIST_GGX, a.x, a.y);
}

/* (T.3) The lobe probabilities: specular reflection, specular transmission, diffuse reflection,
   diffuse transmission (Mitsuba's, normalized). */
typedef struct {
  float spec_reflect, spec_trans, diff_reflect, diff_trans;
} RfThinLobes;
RF_FN RfThinLobes principled_thin_lobes(const RfMaterial* m) {
  float dt = 0.5f * m->lobes.x, st = m->lobes.y;
  RfThinLobes p;
  p.spec_reflect = st * m->spec.y * 0.5f;
  p.spec_trans = st * m->spec.z * 0.5f;
  p.diff_reflect = m->spec.x * (1.0f - st) * (1.0f - dt);
  p.diff_trans = m->k.y * (1.0f - st) * dt;
  float total = p.spec_reflect + p.spec_trans + p.diff_reflect + p.diff_trans;
  float k = total > 0.0f ? 1.0f / total : 0.0f;
  p.spec_reflect *= k, p.spec_trans *= k, p.diff_reflect *= k, p.diff_trans *= k;
  return p;
}

/* The half vector of a pair seen from the front (wo.z > 0): the transmitted direction turned
   back over the sheet first, since the sheet does not bend it. */
RF_FN float3 principled_thin_half(float3 wo, float3 wi) {
  return f3_normalize(wo + make_float3(wi.x, wi.y, fabs(wi.z)));
}

/* (T.2) f * |cos wi| as Mitsuba evaluates it (wo the camera side's), both directions first
   turned so that wo is on the front. */
RF_FN float3 principled_thin_eval_radiance(const RfMaterial* m, float3 wo, float3 wi) {
  if (wo.z == 0.0f) return f3_splat(0.0f);
  if (wo.z < 0.0f) wo = -wo, wi = -wi;
  float ci = wo.z, co = wi.z;
  float dt = 0.5f * m->lobes.x, st = m->lobes.y, spec_tint = m->lobes.z, sheen = m->lobes.w;
  float sheen_tint = m->lobes2.x, flatness = m->lobes2.w;
  float3 base = f4_xyz(m->albedo);
  int reflect = co > 0.0f, refract = co < 0.0f;
  float3 h = principled_thin_half(wo, wi);
  float3 v = f3_splat(0.0f);
  if (st > 0.0f) {
    float F = fresnel_r(dot(wo, h), m->ior);
    if (reflect && principled_facet_ok(h, wo, wi, 1)) {
      float3 Fthin = f3_splat(F);
      if (spec_tint > 0.0f) {
        float lum = luminance(base);
        float3 tint = lum > 0.0f ? base * (1.0f / lum) : f3_splat(1.0f);
        float r0 = sqr((m->ior - 1.0f) / (m->ior + 1.0f));
        Fthin = Fthin + (principled_schlick(tint * r0, dot(wo, h), m->ior) - Fthin) * spec_tint;
      }
      RfMicrofacet md = principled_microfacet(m);
      v = v + Fthin * (st * microfacet_d(md, h) * microfacet_g(md, wo, wi, h) / (4.0f * ci));
    }
    if (refract && principled_facet_ok(h, wo, wi, 0)) {
      RfMicrofacet md = principled_thin_transmission(m);
      v = v + base * (st * (1.0f - F) * microfacet_d(md, h) * microfacet_g(md, wo, wi, h) / (4.0f * ci));
    }
  }
  if (reflect && st < 1.0f && dt < 1.0f) {
    float Fo = principled_schlick_weight(co), Fi = principled_schlick_weight(ci);
    float cd = dot(h, wi);
    float Rr = 2.0f * m->spec.w * cd * cd; /* spec.w: roughness */
    float f = (1.0f - 0.5f * Fi) * (1.0f - 0.5f * Fo) + Rr * (Fo + Fi + Fo * Fi * (Rr - 1.0f));
    if (flatness > 0.0f) {
      float fss90 = 0.5f * Rr;
      float fss = (1.0f + (fss90 - 1.0f) * Fo) * (1.0f + (fss90 - 1.0f) * Fi);
      float f_ss = 1.25f * (fss * (1.0f / (co + ci) - 0.5f) + 0.5f);
      f = f + (f_ss - f) * flatness;
    }
    v = v + base * ((1.0f - st) * (1.0f - dt) * co * RF_INV_PI * f);
    if (sheen > 0.0f) {
      float3 tint = f3_splat(1.0f);
      if (sheen_tint > 0.0f) {
        float lum = luminance(base);
        float3 c = lum > 0.0f ? base * (1.0f / lum) : f3_splat(1.0f);
        tint = f3_splat(1.0f) + (c - f3_splat(1.0f)) * sheen_tint;
      }
      v = v + tint * (sheen * (1.0f - st) * (1.0f - dt) * principled_schlick_weight(fabs(cd)) * co);
    }
  }
  if (refract && st < 1.0f && dt > 0.0f) v = v + base * ((1.0f - st) * dt * RF_INV_PI * fabs(co));
  return v;
}

/* The value in either transport mode. Mitsuba's facet masks make the transmission lobe not
   quite reciprocal (T.2), so light paths (wo the light side's) take the adjoint, f(wi, wo)
   |cos wi|: the BSDF as the camera side sees it, whose integral the path tracer estimates. */
RF_FN float3 principled_thin_eval(const RfMaterial* m, float3 wo, float3 wi, int mode) {
  if (mode == RF_RADIANCE) return principled_thin_eval_radiance(m, wo, wi);
  if (wo.z == 0.0f) return f3_splat(0.0f);
  return principled_thin_eval_radiance(m, wi, wo) * (fabs(wi.z) / fabs(wo.z));
}

/* (T.4) The density of principled_thin_sample() choosing wi: the lobes' mixture. */
RF_FN float principled_thin_pdf(const RfMaterial* m, float3 wo, float3 wi) {
  if (wo.z == 0.0f) return 0.0f;
  if (wo.z < 0.0f) wo = -wo, wi = -wi;
  float co = wi.z;
  int reflect = co > 0.0f, refract = co < 0.0f;
  RfThinLobes p = principled_thin_lobes(m);
  float pdf = 0.0f;
  if (m->lobes.y > 0.0f) {
    float3 h = principled_thin_half(wo, wi);
    float jac = fabs(1.0f / (4.0f * dot(make_float3(wi.x, wi.y, fabs(wi.z)), h))); /* |dh / dwi| */
    if (reflect && principled_facet_ok(h, wo, wi, 1))
      pdf += p.spec_reflect * microfacet_pdf(principled_microfacet(m), wo, h) * jac;
    if (refract && principled_facet_ok(h, wo, wi, 0))
      pdf += p.spec_trans * microfacet_pdf(principled_thin_transmission(m), wo, h) * jac;
  }
  if (reflect) pdf += p.diff_reflect * pdf_cosine_hemisphere(co);
  if (refract) pdf += p.diff_trans * pdf_cosine_hemisphere(-co);
  return pdf;
}

RF_FN RfBsdfSample principled_thin_sample(const RfMaterial* m, float3 wo, float u_lobe, float u1, float u2, int mode) {
  RfBsdfSample s = bsdf_sample_none();
  if (wo.z == 0.0f) return s;
  float side = wo.z > 0.0f ? 1.0f : -1.0f;
  float3 w = wo * side;
  RfThinLobes p = principled_thin_lobes(m);
  float3 wi;
  if (u_lobe < p.spec_reflect) {
    float3 h = microfacet_sample(principled_microfacet(m), w, u1, u2);
    wi = h * (2.0f * dot(w, h)) - w;
    if (!principled_facet_ok(h, w, wi, 1) || wi.z <= 0.0f) return s;
  } else if (u_lobe < p.spec_reflect + p.spec_trans) {
    float3 h = microfacet_sample(principled_thin_transmission(m), w, u1, u2);
    wi = h * (2.0f * dot(w, h)) - w;
    wi.z = -wi.z;
    if (!principled_facet_ok(h, w, wi, 0) || wi.z >= 0.0f) return s;
  } else if (u_lobe < p.spec_reflect + p.spec_trans + p.diff_reflect) {
    wi = sample_cosine_hemisphere(u1, u2);
  } else {
    if (!(p.diff_trans > 0.0f)) return s;
    wi = -sample_cosine_hemisphere(u1, u2);
  }
  s.wi = wi * side;
  s.transmitted = wi.z < 0.0f;
  s.pdf = principled_thin_pdf(m, wo, s.wi);
  if (s.pdf > 0.0f)
    s.weight = principled_thin_eval(m, wo, s.wi, mode) * (1.0f / s.pdf);
  else
    s.pdf = 0.0f;
  return s;
}

#endif
