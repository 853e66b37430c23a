/* rf_sampling.h: warping uniform samples to the distributions the integrators need. */
#ifndef RF_SAMPLING_H
#define RF_SAMPLING_H
#include "rf_math.h"

/* Cosine-weighted hemisphere around +z via Shirley-Chiu concentric disk mapping;
   pdf = cos(theta) / pi. */
RF_FN float2 sample_concentric_disk(float u1, float u2) {
  float a = 2.0f * u1 - 1.0f;
  float b = 2.0f * u2 - 1.0f;
  if (a == 0.0f && b == 0.0f) return make_float2(0.0f, 0.0f);
  float r, phi;
  if (a * a > b * b) {
    r = a;
    phi = (RF_PI / 4.0f) * (b / a);
  } else {
    r = b;
    phi = (RF_PI / 2.0f) - (RF_PI / 4.0f) * (a / b);
  }
  float c;
  float sn = sincos_f(phi, &c);
  return make_float2(r * c, r * sn);
}
RF_FN float3 sample_cosine_hemisphere(float u1, float u2) {
  float2 d = sample_concentric_disk(u1, u2);
  float z = sqrt(maxf(0.0f, 1.0f - d.x * d.x - d.y * d.y));
  return make_float3(d.x, d.y, z);
}
RF_FN float pdf_cosine_hemisphere(float cos_theta) { return cos_theta > 0.0f ? cos_theta * RF_INV_PI : 0.0f; }

/* Uniform direction on the sphere; pdf 1 / (4 pi). */
RF_FN float3 sample_uniform_sphere(float u1, float u2) {
  float z = 1.0f - 2.0f * u1;
  float r = sqrt(maxf(0.0f, 1.0f - z * z));
  float c;
  float s = sincos_f(2.0f * RF_PI * u2, &c);
  return make_float3(r * c, r * s, z);
}

/* Uniform point on a triangle: barycentrics (b1, b2) of v1 and v2, area-uniform
   (the square-root parameterization, pbrt-v3 13.6.5). */
RF_FN float2 sample_triangle_barycentrics(float u1, float u2) {
  float su = sqrt(u1);
  return make_float2(1.0f - su, u2 * su);
}

/* Power heuristic with beta = 2 (Veach's thesis, 9.2.4). */
RF_FN float mis_power(float pdf_a, float pdf_b) {
  float a = pdf_a * pdf_a;
  float b = pdf_b * pdf_b;
  return a + b > 0.0f ? a / (a + b) : 0.0f;
}

/* Index of the first entry of an inclusive CDF that exceeds u (binary search). */
RF_FN int sample_cdf(RF_GLOBAL const float* cdf_base, int stride_floats, int n, float u) {
  int lo = 0;
  int hi = n - 1;
  while (lo < hi) {
    int mid = (lo + hi) >> 1;
    if (cdf_base[mid * stride_floats] > u)
      hi = mid;
    else
      lo = mid + 1;
  }
  return lo;
}

#endif
