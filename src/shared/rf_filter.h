/* rf_filter.h: reconstruction filters (Mitsuba's box, tent and gaussian) within the record
 * format, where every record names one pixel (docs/estimators.md, "Filters", eqs. F1-F5).
 *
 * Pixel p (centre c_p) estimates I_p = integral of k_p(x) L(x) over film positions x, with
 * the separable kernel k_p(x) = w(x - c_p) / Z_p (F1): w the filter, Z_p its integral over the
 * film positions that are sampled (the image, or with sample_border the image and a border
 * of the filter's radius), which is what Mitsuba's film computes by dividing its weighted sum
 * by its sum of weights. Camera samples choose a pixel uniformly and then their position by
 * the kernel (filter importance sampling, F2: the fraction of the Sobol image position is
 * mapped through the inverse of the filter's CDF on the pixel's allowed range); a light-path
 * vertex that projects to film position x chooses pixel q with probability g_q / S, g_q =
 * w(x - c_q) / Z_q and S their sum, and its record is weighted by S (F3). Both are the same
 * estimator for every pixel, so PT, LT and IBPT agree and MIS needs no change.
 * Positions are in pixels, one axis at a time; x is relative to the pixel centre.
 */
#ifndef RF_FILTER_H
#define RF_FILTER_H
#include "rf_math.h"
#include "rf_types.h"

/* The filter's value at offset x (Mitsuba's eval()). */
RF_FN float filter_eval(const RfCamera* c, float x) {
  float ax = fabs(x);
  if (ax > c->filter_radius) return 0.0f;
  if (c->filter == RF_FILTER_TENT) return 1.0f - ax / c->filter_radius;
  if (c->filter == RF_FILTER_GAUSSIAN) return maxf(0.0f, exp(c->filter_alpha * x * x) - c->filter_bias);
  return 1.0f;
}

/* Its integral from -radius to x (F4). */
RF_FN float filter_cdf(const RfCamera* c, float x) {
  float r = c->filter_radius;
  x = clamp(x, -r, r);
  if (c->filter == RF_FILTER_TENT)
    return x < 0.0f ? (x + r) * (x + r) / (2.0f * r) : r - (r - x) * (r - x) / (2.0f * r);
  if (c->filter == RF_FILTER_GAUSSIAN) {
    float k = sqrt(-c->filter_alpha); /* 1 / (sqrt(2) stddev) */
    return 0.886226925f / k * (erf(k * x) + erf(k * r)) - c->filter_bias * (x + r);
  }
  return x + r;
}

/* The film range around pixel `p` (of `size` along the axis) whose positions are sampled:
   the filter's support, cut to the image unless sample_border. */
RF_FN float2 filter_range(const RfCamera* c, int p, int size) {
  float r = c->filter_radius, centre = (float)p + 0.5f;
  if (c->sample_border) return make_float2(-r, r);
  return make_float2(maxf(-r, -centre), minf(r, (float)size - centre));
}

/* An offset in [lo, hi] with density w / (F(hi) - F(lo)), from u uniform (F2, F5). */
RF_FN float filter_sample(const RfCamera* c, float u, float lo, float hi) {
  if (c->filter == RF_FILTER_BOX) return lo + u * (hi - lo);
  float Fa = filter_cdf(c, lo), Fb = filter_cdf(c, hi);
  float t = Fa + u * (Fb - Fa), r = c->filter_radius;
  if (c->filter == RF_FILTER_TENT) {
    float x = t < 0.5f * r ? -r + sqrt(maxf(0.0f, 2.0f * r * t)) : r - sqrt(maxf(0.0f, 2.0f * r * (r - t)));
    return clamp(x, lo, hi);
  }
  /* Gaussian: Newton's method on F(x) = t, kept inside the bracket [lo, hi] */
  float a = lo, b = hi, x = lo + u * (hi - lo);
  for (int i = 0; i < 16; ++i) {
    float f = filter_cdf(c, x) - t;
    if (f > 0.0f)
      b = x;
    else
      a = x;
    float d = filter_eval(c, x);
    float nx = d > 0.0f ? x - f / d : 0.5f * (a + b);
    if (!(nx > a && nx < b)) nx = 0.5f * (a + b);
    if (fabs(nx - x) < 1e-6f * (1.0f + fabs(x))) return nx;
    x = nx;
  }
  return x;
}

/* 1 when a light record's pixel is a choice among several (the box filter's is the pixel its
   film position falls in: no random number is drawn for it). */
RF_FN int filter_needs_choice(const RfCamera* c) { return c->filter != RF_FILTER_BOX || c->sample_border; }

/* A camera sample's film position along one axis: the pixel its Sobol position `pos` falls
   in, then the offset from that pixel's centre drawn by the kernel with the position's
   fraction (the box filter keeps the position itself). */
RF_FN_HOT float filter_camera_position(const RfCamera* c, float pos, uint pixel, int size) {
  if (c->filter == RF_FILTER_BOX && !c->sample_border) return pos;
  float frac = clamp(pos - (float)pixel, 0.0f, 0.99999994f);
  float2 range = filter_range(c, (int)pixel, size);
  return (float)pixel + 0.5f + filter_sample(c, frac, range.x, range.y);
}

/* A light-path record's pixel along one axis for film coordinate f (pixels from the image's
   edge): returns the pixel and multiplies *weight by S (F3). `u` chooses and is rescaled for
   reuse on the next axis. -1 when no pixel's kernel reaches f. */
RF_NOINLINE int filter_choose_pixel(const RfCamera* c, float f, int size, float* u, float* weight) {
  float r = c->filter_radius;
  int first = (int)ceil(f - 0.5f - r), last = (int)floor(f - 0.5f + r);
  if (c->filter == RF_FILTER_BOX) first = last = (int)floor(f);
  if (first < 0) first = 0;
  if (last > size - 1) last = size - 1;
  if (first > last) return -1;
  if (c->filter == RF_FILTER_BOX && !c->sample_border) return first;
  float S = 0.0f;
  for (int q = first; q <= last; ++q) {
    float2 range = filter_range(c, q, size);
    float Z = filter_cdf(c, range.y) - filter_cdf(c, range.x);
    S += Z > 0.0f ? filter_eval(c, f - ((float)q + 0.5f)) / Z : 0.0f;
  }
  if (!(S > 0.0f)) return -1;
  float target = *u * S, acc = 0.0f;
  int chosen = last;
  for (int q = first; q <= last; ++q) {
    float2 range = filter_range(c, q, size);
    float Z = filter_cdf(c, range.y) - filter_cdf(c, range.x);
    float g = Z > 0.0f ? filter_eval(c, f - ((float)q + 0.5f)) / Z : 0.0f;
    if (g > 0.0f && target < acc + g) {
      *u = clamp((target - acc) / g, 0.0f, 0.99999994f);
      chosen = q;
      break;
    }
    acc += g;
  }
  *weight *= S;
  return chosen;
}

#endif
