/* rf_microfacet.h: the GGX (Trowbridge-Reitz) microfacet distribution, isotropic, with
 * Smith's separable masking-shadowing and sampling of the visible normals, as Mitsuba's
 * `roughconductor` with distribution="ggx" (Walter et al. 2007; Heitz 2018, "Sampling the GGX
 * distribution of visible normals"). Directions in the local frame, normal +z.
 */
#ifndef RF_MICROFACET_H
#define RF_MICROFACET_H
#include "rf_math.h"

/* D(m) = 1 / (pi a^2 cos^4 (1 + tan^2 / a^2)^2) = a^2 / (pi ((a^2 - 1) cos^2 + 1)^2) */
RF_FN float ggx_d(float3 m, float alpha) {
  float c2 = m.z * m.z;
  if (c2 <= 0.0f) return 0.0f;
  float a2 = alpha * alpha;
  float t = c2 * (a2 - 1.0f) + 1.0f;
  return a2 / (RF_PI * t * t);
}

/* Smith G1 for GGX: 2 / (1 + sqrt(1 + a^2 tan^2)), zero on the wrong side of m. */
RF_FN float ggx_g1(float3 v, float3 m, float alpha) {
  if (dot(v, m) * v.z <= 0.0f) return 0.0f;
  float c2 = v.z * v.z;
  float t2 = (1.0f - c2) / c2;
  return 2.0f / (1.0f + sqrt(1.0f + alpha * alpha * t2));
}

/* A visible normal for direction v (v.z > 0), Heitz 2018, listing 1. */
RF_FN float3 ggx_sample_visible(float3 v, float alpha, float u1, float u2) {
  float3 vh = f3_normalize(make_float3(alpha * v.x, alpha * v.y, v.z));
  float lensq = vh.x * vh.x + vh.y * vh.y;
  float3 t1 = lensq > 0.0f ? make_float3(-vh.y, vh.x, 0.0f) * (1.0f / sqrt(lensq)) : make_float3(1.0f, 0.0f, 0.0f);
  float3 t2 = cross(vh, t1);
  float r = sqrt(u1);
  float phi = 2.0f * RF_PI * u2;
  float c;
  float sn = sincos_f(phi, &c);
  float p1 = r * c, p2 = r * sn;
  float s = 0.5f * (1.0f + vh.z);
  p2 = (1.0f - s) * sqrt(maxf(0.0f, 1.0f - p1 * p1)) + s * p2;
  float3 nh = t1 * p1 + t2 * p2 + vh * sqrt(maxf(0.0f, 1.0f - p1 * p1 - p2 * p2));
  return f3_normalize(make_float3(alpha * nh.x, alpha * nh.y, maxf(1e-7f, nh.z)));
}

/* pdf of a visible normal m for v: G1(v, m) |v.m| D(m) / v.z */
RF_FN float ggx_pdf_visible(float3 v, float3 m, float alpha) {
  if (v.z <= 0.0f) return 0.0f;
  return ggx_g1(v, m, alpha) * fabs(dot(v, m)) * ggx_d(m, alpha) / v.z;
}

/* Fresnel reflectance of a conductor with complex index eta + i k, unpolarized (exact). */
RF_FN float fresnel_conductor(float cos_i, float eta, float k) {
  float c2 = cos_i * cos_i, s2 = 1.0f - c2;
  float e2 = eta * eta, k2 = k * k;
  float t0 = e2 - k2 - s2;
  float a2b2 = sqrt(maxf(0.0f, t0 * t0 + 4.0f * e2 * k2));
  float a = sqrt(maxf(0.0f, 0.5f * (a2b2 + t0)));
  float t1 = a2b2 + c2;
  float t2 = 2.0f * cos_i * a;
  float rs = (t1 - t2) / (t1 + t2);
  float t3 = c2 * a2b2 + s2 * s2;
  float t4 = t2 * s2;
  float rp = rs * (t3 - t4) / (t3 + t4);
  return 0.5f * (rp + rs);
}

#endif
