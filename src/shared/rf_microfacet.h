/* rf_microfacet.h: microfacet distributions for the rough materials: GGX (Trowbridge-Reitz)
 * and Beckmann, anisotropic (alpha_u along the shading tangent x, alpha_v along y), with
 * Smith's separable masking-shadowing (Walter et al. 2007). GGX samples the visible normals
 * (Heitz 2018, "Sampling the GGX distribution of visible normals"); Beckmann samples D(m)
 * cos(theta_m) through its Gaussian slope distribution. Mitsuba's G1 for Beckmann is Walter's
 * rational approximation of the exact erf form; so is this one. Directions are in the local
 * frame, normal +z.
 */
#ifndef RF_MICROFACET_H
#define RF_MICROFACET_H
#include "rf_math.h"
#include "rf_types.h"

typedef struct {
  float ax, ay;
  int type; /* RF_DIST_* (rf_types.h) */
} RfMicrofacet;

RF_FN RfMicrofacet microfacet_make(int type, float ax, float ay) {
  RfMicrofacet d;
  d.type = type;
  d.ax = maxf(ax, 1e-4f);
  d.ay = maxf(ay, 1e-4f);
  return d;
}

/* D(m) for a normal m in the upper hemisphere. */
RF_FN float microfacet_d(RfMicrofacet d, float3 m) {
  float c2 = m.z * m.z;
  if (c2 <= 0.0f) return 0.0f;
  float sx = m.x / d.ax, sy = m.y / d.ay;
  if (d.type == RF_DIST_BECKMANN) { /* Beckmann: exp(-tan^2 (cos^2/ax^2 + sin^2/ay^2)) / (pi ax ay cos^4) */
    return exp(-(sx * sx + sy * sy) / c2) / (RF_PI * d.ax * d.ay * c2 * c2);
  }
  float t = sx * sx + sy * sy + c2; /* GGX: 1 / (pi ax ay ((x/ax)^2 + (y/ay)^2 + z^2)^2) */
  return 1.0f / (RF_PI * d.ax * d.ay * t * t);
}

/* Smith G1(v, m); zero where v is on the other side of m than of the macro surface. */
RF_FN float microfacet_g1(RfMicrofacet d, float3 v, float3 m) {
  if (dot(v, m) * v.z <= 0.0f) return 0.0f;
  float xy2 = v.x * v.x + v.y * v.y;
  if (xy2 <= 0.0f) return 1.0f;
  /* roughness projected on the direction's azimuth, times tan(theta) */
  float a2t2 = (d.ax * d.ax * v.x * v.x + d.ay * d.ay * v.y * v.y) / (v.z * v.z);
  if (d.type == RF_DIST_BECKMANN) {
    float a = 1.0f / sqrt(a2t2);
    if (a >= 1.6f) return 1.0f;
    return (3.535f * a + 2.181f * a * a) / (1.0f + 2.276f * a + 2.577f * a * a);
  }
  return 2.0f / (1.0f + sqrt(1.0f + a2t2));
}

RF_FN float microfacet_g(RfMicrofacet d, float3 wo, float3 wi, float3 m) {
  return microfacet_g1(d, wo, m) * microfacet_g1(d, wi, m);
}

/* A normal for direction v (v.z > 0): a visible normal for GGX, D cos-distributed for Beckmann. */
RF_FN float3 microfacet_sample(RfMicrofacet d, float3 v, float u1, float u2) {
  if (d.type == RF_DIST_BECKMANN) {
    /* Beckmann slopes are Gaussian: P22 = exp(-(x/ax)^2 - (y/ay)^2) / (pi ax ay) */
    float r = sqrt(-log(maxf(1.0f - u1, 1e-12f)));
    float c;
    float s = sincos_f(2.0f * RF_PI * u2, &c);
    return f3_normalize(make_float3(-d.ax * r * c, -d.ay * r * s, 1.0f));
  }
  float3 vh = f3_normalize(make_float3(d.ax * v.x, d.ay * v.y, v.z));
  float lensq = vh.x * vh.x + vh.y * vh.y;
  float3 t1 = lensq > 0.0f ? make_float3(-vh.y, vh.x, 0.0f) * (1.0f / sqrt(lensq)) : make_float3(1.0f, 0.0f, 0.0f);
  float3 t2 = cross(vh, t1);
  float r = sqrt(u1);
  float c;
  float sn = sincos_f(2.0f * RF_PI * u2, &c);
  float p1 = r * c, p2 = r * sn;
  float s = 0.5f * (1.0f + vh.z);
  p2 = (1.0f - s) * sqrt(maxf(0.0f, 1.0f - p1 * p1)) + s * p2;
  float3 nh = t1 * p1 + t2 * p2 + vh * sqrt(maxf(0.0f, 1.0f - p1 * p1 - p2 * p2));
  return f3_normalize(make_float3(d.ax * nh.x, d.ay * nh.y, maxf(1e-7f, nh.z)));
}

/* The density of microfacet_sample() choosing m for v (v.z > 0). */
RF_FN float microfacet_pdf(RfMicrofacet d, float3 v, float3 m) {
  if (v.z <= 0.0f || m.z <= 0.0f) return 0.0f;
  if (d.type == RF_DIST_BECKMANN) return microfacet_d(d, m) * m.z;
  return microfacet_g1(d, v, m) * fabs(dot(v, m)) * microfacet_d(d, m) / v.z;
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
