// chi2.h: chi-square goodness of fit: of counts in bins (chi2_counts), and the adapter for
// direction samplers (chi2_test, STYLE 6).
//
// A sampler maps (u1, u2) to a unit direction (or reports failure); a pdf gives the solid-
// angle density it claims. Directions are binned on the sphere by (cos theta, phi); the
// expected count of each bin integrates the pdf over the bin (midpoint rule on a finer grid);
// bins with low expectation are pooled; the statistic is compared with the chi-square
// quantile at significance `alpha` (Wilson-Hilferty approximation).
//
// The default significance is the suite's: 1 % that any of its chi-square tests fails for a
// correct sampler, shared among them by Sidak's correction, as Mitsuba's chi-square tests do.
// At 1 % each, the suite's 60 or so tests (BSDFs x incident directions, lights, filters) would
// fail about half the time on some fixed seed: one did, at p = 5e-4, once the order in which
// the two uniforms are drawn stopped depending on the compiler (eight other seeds passed it).
#pragma once
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "shared/rf_math.h"

namespace rf::test {

struct Chi2Result {
  double statistic = 0, threshold = 0;
  int dof = 0;
  bool passed = false;
  std::string message;
};

inline double normal_quantile(double p) {
  // Acklam's rational approximation; accurate to ~1e-9, enough for a test threshold.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  double q, r;
  if (p < 0.02425) {
    q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - 0.02425) return -normal_quantile(1 - p);
  q = p - 0.5;
  r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

// Upper quantile of chi-square with k degrees of freedom (Wilson-Hilferty).
// The chi-square tests in the suite, at most (tests/test_*.cpp call chi2_test or chi2_counts).
constexpr int kChi2Tests = 128;
inline double suite_alpha() { return 1.0 - std::pow(0.99, 1.0 / kChi2Tests); }

inline double chi2_quantile(double alpha, int k) {
  double z = normal_quantile(1.0 - alpha);
  double h = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - h + z * std::sqrt(h), 3.0);
}

// Pearson's statistic of observed against expected counts per bin; bins expected to hold
// fewer than 5 samples are pooled. Fails outright for samples where the expectation is zero.
inline Chi2Result chi2_counts(const std::vector<double>& observed, const std::vector<double>& expected,
                              double alpha = suite_alpha()) {
  Chi2Result res;
  double pooled_obs = 0, pooled_exp = 0;
  int cells = 0;
  for (size_t i = 0; i < observed.size(); ++i) {
    if (expected[i] < 5.0) {
      pooled_obs += observed[i];
      pooled_exp += expected[i];
      if (expected[i] == 0.0 && observed[i] > 0) {
        res.message = "sample landed where the pdf is zero";
        return res;
      }
      continue;
    }
    res.statistic += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    ++cells;
  }
  if (pooled_exp >= 5.0) {
    res.statistic += (pooled_obs - pooled_exp) * (pooled_obs - pooled_exp) / pooled_exp;
    ++cells;
  } else if (pooled_obs > 5.0 * std::max(1.0, pooled_exp) + 10.0) {
    res.message = "too many samples where the pdf is tiny";
    return res;
  }
  res.dof = cells - 1;
  res.threshold = chi2_quantile(alpha, std::max(1, res.dof));
  res.passed = res.dof > 0 && res.statistic < res.threshold;
  res.message = "chi2 " + std::to_string(res.statistic) + " vs threshold " + std::to_string(res.threshold) + " (dof " +
                std::to_string(res.dof) + ")";
  return res;
}

using DirSampler = std::function<bool(float u1, float u2, float3& dir)>;
using DirPdf = std::function<float(float3 dir)>;

inline Chi2Result chi2_test(const DirSampler& sample, const DirPdf& pdf, int samples = 200000, int theta_bins = 10,
                            int phi_bins = 20, double alpha = suite_alpha(), unsigned seed = 1) {
  const int nb = theta_bins * phi_bins;
  std::vector<double> observed(nb, 0.0), expected(nb, 0.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  // Bins are laid out about the x axis (the binning pole), so that lobes about the shading
  // normal, which are the narrowest, do not fall on a pole where bins are thin slivers.
  auto bin_of = [&](float3 d) {
    int ti = std::min(theta_bins - 1, static_cast<int>((d.x + 1.0f) * 0.5f * theta_bins));
    float phi = std::atan2(d.z, d.y);
    if (phi < 0) phi += 2.0f * RF_PI;
    int pi = std::min(phi_bins - 1, static_cast<int>(phi / (2.0f * RF_PI) * phi_bins));
    return ti * phi_bins + pi;
  };
  for (int i = 0; i < samples; ++i) {
    float3 d;
    const float u1 = U(rng), u2 = U(rng);  // in this order on every compiler (not as arguments)
    if (sample(u1, u2, d)) observed[bin_of(d)] += 1.0;
  }
  // Bins are uniform in cos(theta) and phi, so each has solid angle 4 pi / nb; integrate the
  // pdf over it with a 48x48 midpoint rule (fine enough for lobes narrower than a bin, such as
  // refraction through a slightly rough interface near the pole).
  const int sub = 48;
  for (int ti = 0; ti < theta_bins; ++ti)
    for (int pi = 0; pi < phi_bins; ++pi) {
      double acc = 0;
      for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b) {
          double z = -1.0 + 2.0 * (ti + (a + 0.5) / sub) / theta_bins;
          double phi = 2.0 * RF_PI * (pi + (b + 0.5) / sub) / phi_bins;
          double r = std::sqrt(std::max(0.0, 1.0 - z * z));
          acc += pdf(make_float3(static_cast<float>(z), static_cast<float>(r * std::cos(phi)),
                                 static_cast<float>(r * std::sin(phi))));
        }
      expected[ti * phi_bins + pi] = acc / (sub * sub) * (4.0 * RF_PI / nb) * samples;
    }
  return chi2_counts(observed, expected, alpha);
}

}  // namespace rf::test
