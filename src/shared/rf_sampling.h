/* rf_sampling.h: warping uniform samples to the distributions the integrators need. */
#ifndef RF_SAMPLING_H
#define RF_SAMPLING_H
#include "rf_math.h"

/* sin and cos of |x| <= pi/4 by their Taylor polynomials to x^9 and x^8: errors below 2e-9
   and 3e-8 there (the next terms at pi/4), within a float's rounding. The disk mapping's
   angles lie in that range; inline, without libm's range reduction (sincosf was 2 % of native
   path tracing, docs/devices.md). */
RF_FN float sin_quarter(float x) {
  float x2 = x * x;
  return x * (1.0f + x2 * (-1.0f / 6.0f + x2 * (1.0f / 120.0f + x2 * (-1.0f / 5040.0f + x2 * (1.0f / 362880.0f)))));
}
RF_FN float cos_quarter(float x) {
  float x2 = x * x;
  return 1.0f + x2 * (-0.5f + x2 * (1.0f / 24.0f + x2 * (-1.0f / 720.0f + x2 * (1.0f / 40320.0f))));
}

/* Cosine-weighted hemisphere around +z via Shirley-Chiu concentric disk mapping;
   pdf = cos(theta) / pi. The angle is pi/4 b/a, or pi/2 - pi/4 a/b, whose cosine and sine
   are the sine and cosine of pi/4 a/b. Which of the two applies is a coin flip: selects,
   not branches (the mispredicted branch was most of this function's time, native perf). */
RF_FN float2 sample_concentric_disk(float u1, float u2) {
  float a = 2.0f * u1 - 1.0f;
  float b = 2.0f * u2 - 1.0f;
  if (a == 0.0f && b == 0.0f) return make_float2(0.0f, 0.0f);
  const int first = a * a > b * b;
  const float r = first ? a : b;
  const float x = (RF_PI / 4.0f) * ((first ? b : a) / r);
  const float c = r * cos_quarter(x), s = r * sin_quarter(x);
  return make_float2(first ? c : s, first ? s : c);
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

/* Index of the first entry of an inclusive CDF that exceeds u (binary search). The halving
   is written as selects: which half u falls in is a coin flip the branch predictor loses. */
RF_FN int sample_cdf(RF_GLOBAL const float* cdf_base, int stride_floats, int n, float u) {
  int lo = 0;
  int hi = n - 1;
  while (lo < hi) {
    int mid = (lo + hi) >> 1;
    int right = cdf_base[mid * stride_floats] <= u;
    lo = right ? mid + 1 : lo;
    hi = right ? hi : mid;
  }
  return lo;
}

#endif
