/* rf_bsdf.h: the one dispatcher over the BSDFs (STYLE 4): each BSDF has its own header
 * (rf_bsdf_*.h: its flags function, eval, pdf, sample and, for delta lobes, the lobe
 * probability), and this file switches on the material's type. Conventions of every
 * operation: rf_bsdf_common.h.
 *
 * A material's flags (rf_types.h, RF_BSDF_*) are computed once, on the host, by
 * bsdf_flags() and stored in RfMaterial.flags: the integrators ask them, never the type.
 *
 * An opacity mask (Mitsuba's `mask`) wraps any BSDF: with probability 1 - opacity a sample
 * passes straight through (a delta transmission of weight 1, the `null` lobe), otherwise the
 * wrapped BSDF scatters; eval and pdf are the wrapped ones times the opacity (Mitsuba's
 * mask.cpp). Shadow rays and camera connections are blocked by masked surfaces, as in Mitsuba:
 * light that passes is carried by the null lobe's vertex, a delta vertex like any other.
 *
 * A blend (Mitsuba's blendbsdf, RF_MAT_BLEND) and a two-faced material (RF_MAT_TWO_FACED)
 * never reach these functions: material_at() (rf_pt.h) resolves them at each vertex to one of
 * their two materials (docs/materials.md, B).
 *
 * Adding a BSDF: its header, a type tag (rf_types.h), a case in each switch below, and its
 * parser in the scene loader (src/scene/mitsuba/bsdfs.cpp).
 */
#ifndef RF_BSDF_H
#define RF_BSDF_H
#include "rf_bsdf_conductor.h"
#include "rf_bsdf_dielectric.h"
#include "rf_bsdf_diffuse.h"
#include "rf_bsdf_plastic.h"
#include "rf_bsdf_principled.h"
#include "rf_bsdf_principled_thin.h"
#include "rf_bsdf_rough_dielectric.h"

/* The flags of a material: its BSDF's own, and what the material adds to them (a twosided
   wrapper, an opacity mask, textures or an anisotropic frame that need uv, a bump or normal
   map). */
RF_FN uint bsdf_flags(RfMaterial m) {
  uint f = 0u;
  switch (m.type) {
    case RF_MAT_DIFFUSE:
      f = diffuse_flags();
      break;
    case RF_MAT_MIRROR:
      f = conductor_flags(0);
      break;
    case RF_MAT_ROUGH_CONDUCTOR:
      f = conductor_flags(1);
      break;
    case RF_MAT_GLASS:
      f = dielectric_flags();
      break;
    case RF_MAT_THIN_DIELECTRIC:
      f = thin_dielectric_flags();
      break;
    case RF_MAT_ROUGH_DIELECTRIC:
      f = rough_dielectric_flags();
      break;
    case RF_MAT_PLASTIC:
      f = plastic_flags(0);
      break;
    case RF_MAT_ROUGH_PLASTIC:
      f = plastic_flags(1);
      break;
    case RF_MAT_PRINCIPLED:
      f = principled_flags(&m);
      break;
    case RF_MAT_PRINCIPLED_THIN:
      f = principled_thin_flags(&m);
      break;
    default: /* RF_MAT_NONE: absorbs; blends and two-faced materials: their parts have the flags */
      break;
  }
  if (m.two_sided) f |= RF_BSDF_TWO_SIDED;
  if (m.opacity < 1.0f || m.opacity_texture >= 0) f |= RF_BSDF_NULL | RF_BSDF_DELTA;
  if (m.texture >= 0 || m.opacity_texture >= 0 || m.alpha_u != m.alpha_v) f |= RF_BSDF_NEEDS_UV;
  if (m.map != RF_MAP_NONE) f |= RF_BSDF_MAPPED | RF_BSDF_NEEDS_UV;
  return f;
}

/* No lobe but delta ones (and the null lobe): no next-event estimation, no connection. */
RF_FN int bsdf_is_delta(RfMaterial m) { return (m.flags & RF_BSDF_SMOOTH) == 0u; }

/* Every BSDF function (these dispatchers, the per-BSDF ones, the map and shading functions of
   rf_bump.h and rf_pt.h) takes the material by pointer (private memory on an OpenCL device):
   by value, the host compiler copied its 224 bytes into every call it did not inline, 4 % of
   the native device's pt time in memcpy (perf, cornell.xml). By pointer, on this 2-core AMD
   EPYC (2026-12-22, medians of interleaved rounds, M samples/s): cornell.xml pt 1.262 -> 1.388,
   lt 1.056 -> 1.136, ibpt 0.537 -> 0.587; PoCL the same. principled_at alone takes a copy: it
   returns the material with its textured alphas. */
RF_FN float3 bsdf_eval_nested(const RfMaterial* m, RF_GLOBAL const float* data, float3 wo, float3 wi, int mode) {
  switch (m->type) {
    case RF_MAT_DIFFUSE:
      return diffuse_eval(m, wo, wi);
    case RF_MAT_ROUGH_CONDUCTOR:
      return rough_conductor_eval(m, wo, wi);
    case RF_MAT_ROUGH_DIELECTRIC:
      return rough_dielectric_eval(m, wo, wi, mode);
    case RF_MAT_PLASTIC:
    case RF_MAT_ROUGH_PLASTIC:
      return plastic_eval(m, data, wo, wi);
    case RF_MAT_PRINCIPLED:
      return principled_eval(m, wo, wi, mode);
    case RF_MAT_PRINCIPLED_THIN:
      return principled_thin_eval(m, wo, wi, mode);
    default: /* delta only, or none */
      return f3_splat(0.0f);
  }
}

RF_FN float bsdf_pdf_nested(const RfMaterial* m, RF_GLOBAL const float* data, float3 wo, float3 wi) {
  switch (m->type) {
    case RF_MAT_DIFFUSE:
      return diffuse_pdf(wo, wi);
    case RF_MAT_ROUGH_CONDUCTOR:
      return rough_conductor_pdf(m, wo, wi);
    case RF_MAT_ROUGH_DIELECTRIC:
      return rough_dielectric_pdf(m, wo, wi);
    case RF_MAT_PLASTIC:
    case RF_MAT_ROUGH_PLASTIC:
      return plastic_pdf(m, data, wo, wi);
    case RF_MAT_PRINCIPLED:
      return principled_pdf(m, wo, wi);
    case RF_MAT_PRINCIPLED_THIN:
      return principled_thin_pdf(m, wo, wi);
    default:
      return 0.0f;
  }
}

RF_FN RfBsdfSample bsdf_sample_nested(const RfMaterial* m, RF_GLOBAL const float* data, float3 wo, float u_lobe,
                                      float u1, float u2, int mode) {
  switch (m->type) {
    case RF_MAT_DIFFUSE:
      return diffuse_sample(m, wo, u1, u2);
    case RF_MAT_MIRROR:
      return conductor_sample(m, wo);
    case RF_MAT_ROUGH_CONDUCTOR:
      return rough_conductor_sample(m, wo, u1, u2);
    case RF_MAT_GLASS:
      return dielectric_sample(m, wo, u_lobe, mode);
    case RF_MAT_THIN_DIELECTRIC:
      return thin_dielectric_sample(m, wo, u_lobe);
    case RF_MAT_ROUGH_DIELECTRIC:
      return rough_dielectric_sample(m, wo, u_lobe, u1, u2, mode);
    case RF_MAT_PLASTIC:
    case RF_MAT_ROUGH_PLASTIC:
      return plastic_sample(m, data, wo, u_lobe, u1, u2);
    case RF_MAT_PRINCIPLED:
      return principled_sample(m, wo, u_lobe, u1, u2, mode);
    case RF_MAT_PRINCIPLED_THIN:
      return principled_thin_sample(m, wo, u_lobe, u1, u2, mode);
    default:
      return bsdf_sample_none();
  }
}

/* The probability of the delta lobe from wo to wi (1 for single-lobe deltas). */
RF_FN float bsdf_delta_lobe_prob_nested(const RfMaterial* m, RF_GLOBAL const float* data, float3 wo, float3 wi) {
  switch (m->type) {
    case RF_MAT_GLASS:
      return dielectric_delta_lobe_prob(m, wo, wi);
    case RF_MAT_THIN_DIELECTRIC:
      return thin_dielectric_delta_lobe_prob(m, wo, wi);
    case RF_MAT_PLASTIC:
      return plastic_delta_lobe_prob(m, data, wo);
    default:
      return 1.0f;
  }
}

/* f * |cos wi| of the non-delta lobes (the mask's opacity included). */
RF_FN float3 bsdf_eval(const RfMaterial* m, RF_GLOBAL const float* data, float3 wo, float3 wi, int mode) {
  return bsdf_eval_nested(m, data, wo, wi, mode) * m->opacity;
}

/* Solid-angle density of bsdf_sample() choosing wi through a non-delta lobe. */
RF_FN float bsdf_pdf(const RfMaterial* m, RF_GLOBAL const float* data, float3 wo, float3 wi) {
  return bsdf_pdf_nested(m, data, wo, wi) * m->opacity;
}

/* u_lobe chooses among lobes (null or not, reflection or transmission, coat or base); (u1,
   u2) the direction. For a delta sample, pdf is the probability of its lobe, which MIS uses
   in place of a density (both directions of a delta vertex share it: the Fresnel terms are
   symmetric, see bsdf_delta_lobe_prob). */
RF_FN_HOT RfBsdfSample bsdf_sample(const RfMaterial* m, RF_GLOBAL const float* data, float3 wo, float u_lobe, float u1,
                                   float u2, int mode) {
  if ((m->flags & RF_BSDF_NULL) != 0u) {
    if (u_lobe >= m->opacity) {
      RfBsdfSample s = bsdf_sample_none();
      s.wi = -wo;
      s.pdf = 1.0f - m->opacity;
      s.weight = f3_splat(1.0f);
      s.is_delta = 1;
      s.transmitted = 1;
      s.null_lobe = 1;
      return s;
    }
    u_lobe = u_lobe / m->opacity;
  }
  RfBsdfSample s = bsdf_sample_nested(m, data, wo, u_lobe, u1, u2, mode);
  s.pdf *= m->opacity;
  return s;
}

/* The probability of the delta lobe a sample from wo to wi followed: the null lobe's, or the
   wrapped BSDF's lobe times the opacity. Callers pass the sample's null_lobe. */
RF_FN float bsdf_delta_lobe_prob(const RfMaterial* m, RF_GLOBAL const float* data, float3 wo, float3 wi,
                                 int null_lobe) {
  if (null_lobe) return 1.0f - m->opacity;
  return bsdf_delta_lobe_prob_nested(m, data, wo, wi) * m->opacity;
}

#endif
