// The Markov chains of PSSMLT and MMLT (src/shared/rf_mlt.h, docs/estimators.md "MLT"): the
// small step's symmetry, the acceptance rule, the bootstrap's normalization, reproducibility,
// and the chains' memory.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "chi2.h"
#include "render/markov.h"
#include "shared/rf_mlt.h"
#include "test_util.h"

using namespace rf;
using rf::test::On;
using rf::test::render_scene;

namespace {

// The distance of two points on the circle [0,1).
double circle_distance(double a, double b) {
  double d = std::fabs(a - b);
  return std::min(d, 1.0 - d);
}

}  // namespace

// The small step u -> v with random number r is undone by the step from v with r shifted by
// one half (the same offset, the other direction). r -> r +- 1/2 preserves the uniform
// measure, so the proposal density is symmetric, T(u -> v) = T(v -> u), which the acceptance
// min(1, I'/I) needs (equation MLT.2). The offsets are Kelemen's: between s1 and s2, with
// ln(offset) uniform in between.
TEST(Mlt, SmallStepIsSymmetricWithKelemensOffsets) {
  const double s1 = RF_MLT_SMALL_STEP_MIN, s2 = RF_MLT_SMALL_STEP_MAX;
  int bins[10] = {};
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const float u = mlt_random(7u, 0u, static_cast<rf_u64>(i), 0u);
    const float r = mlt_random(7u, 0u, static_cast<rf_u64>(i), 1u);
    const float v = mlt_perturb(u, r);
    ASSERT_GE(v, 0.0f);
    ASSERT_LT(v, 1.0f);
    const float back = mlt_perturb(v, r < 0.5f ? r + 0.5f : r - 0.5f);
    ASSERT_LT(circle_distance(back, u), 2e-7) << "u " << u << " r " << r << " v " << v << " back " << back;
    const double dv = circle_distance(u, v);
    ASSERT_GE(dv, s1 * (1 - 1e-4)) << u << " " << r;
    ASSERT_LE(dv, s2 * (1 + 1e-4)) << u << " " << r;
    const int b = static_cast<int>(10.0 * std::log(dv / s1) / std::log(s2 / s1));
    bins[std::clamp(b, 0, 9)] += 1;
  }
  // ln(offset) uniform: chi-square over 10 bins, bound the 0.001 quantile of 9 degrees
  double stat = 0;
  for (int b : bins) stat += (b - n / 10.0) * (b - n / 10.0) / (n / 10.0);
  EXPECT_LT(stat, test::chi2_quantile(0.001, 9));
}

// The acceptance rule on known contributions, and a whole chain of rf_mlt.h's steps (small
// steps, large steps with probability 0.3, the acceptance, the expected-value weights of the
// current and the proposed state) on a one-dimensional target f(u) = 0.1 + u^2 on 20 bins:
// the chains' weighted histogram converges to f / integral f. 64 independent chains give the
// variance of the mean; bound: twice the 0.001 quantile of chi-square with 20 degrees.
TEST(Mlt, ChainsFollowTheirTargetUnderTheAcceptanceRule) {
  EXPECT_EQ(mlt_acceptance(2.0f, 1.0f), 0.5f);
  EXPECT_EQ(mlt_acceptance(1.0f, 2.0f), 1.0f);
  EXPECT_EQ(mlt_acceptance(1.0f, 0.0f), 0.0f);
  EXPECT_EQ(mlt_acceptance(0.0f, 0.5f), 1.0f);  // a chain on nothing moves to anything

  auto f = [](double u) { return 0.1 + u * u; };
  const double integral = 0.1 + 1.0 / 3.0;
  constexpr int kBins = 20, kChains = 64, kSteps = 40000;
  std::vector<std::vector<double>> hist(kChains, std::vector<double>(kBins, 0.0));
  for (int c = 0; c < kChains; ++c) {
    float cur = mlt_random(3u, static_cast<uint>(c), ~0ull, 0u);  // a start from the uniform ...
    // ... resampled in proportion to f, as the bootstrap starts the chains: the chain is in
    // its stationary distribution from its first step (rejection sampling of the start).
    for (uint k = 1; f(cur) < (0.1 + 1.0) * mlt_random(3u, static_cast<uint>(c), ~0ull, k); ++k)
      cur = mlt_random(3u, static_cast<uint>(c), ~0ull, 1000u + k);
    for (int t = 0; t < kSteps; ++t) {
      const rf_u64 step = static_cast<rf_u64>(t);
      const bool large = mlt_random(3u, static_cast<uint>(c), step, RF_MLT_USE_LARGE(1u)) < 0.3f;
      const float x = mlt_random(3u, static_cast<uint>(c), step, 0u);
      const float prop = large ? x : mlt_perturb(cur, x);
      const float a = mlt_acceptance(static_cast<float>(f(cur)), static_cast<float>(f(prop)));
      hist[c][std::min(kBins - 1, static_cast<int>(cur * kBins))] += (1.0 - a) / kSteps;
      hist[c][std::min(kBins - 1, static_cast<int>(prop * kBins))] += a / kSteps;
      if (mlt_random(3u, static_cast<uint>(c), step, RF_MLT_USE_ACCEPT(1u)) < a) cur = prop;
    }
  }
  double stat = 0;
  for (int b = 0; b < kBins; ++b) {
    const double lo = static_cast<double>(b) / kBins, hi = lo + 1.0 / kBins;
    const double expect = (0.1 * (hi - lo) + (hi * hi * hi - lo * lo * lo) / 3.0) / integral;
    double mean = 0, var = 0;
    for (auto& h : hist) mean += h[b] / kChains;
    for (auto& h : hist) var += (h[b] - mean) * (h[b] - mean) / (kChains - 1);
    stat += (mean - expect) * (mean - expect) / (var / kChains);
  }
  EXPECT_LT(stat, 2.0 * test::chi2_quantile(0.001, kBins));
}

// In the furnace (a closed sphere of albedo a emitting 1 everywhere) every pixel sees
// (1 - a^depth) / (1 - a). The bootstrap's b is the image's mean luminance (equation MLT.4),
// so it is unbiased against that value, and the image mean with it. Four seeds per case give
// the noise of the image mean (the chains correlate pixels, so their spread does not); bound:
// 5 standard errors plus 0.2 %.
TEST(Mlt, BootstrapAndImageAreUnbiasedInTheFurnace) {
  const float a = 0.5f;
  Scene scene = furnace_scene(a, 1.0f);
  for (On on : {On::OpenCL, On::Native})
    for (const char* in : {"pssmlt", "mmlt"})
      for (int depth : {1, 3}) {
        SCOPED_TRACE(std::string(in) + " depth " + std::to_string(depth) + " on " + test::on_name(on));
        const double expect = (1.0 - std::pow(a, depth)) / (1.0 - a);
        std::vector<double> means;
        for (int seed = 0; seed < 4; ++seed) {
          RenderSettings s;
          s.integrator = &integrator_named(in);
          s.samples = 32 * 32 * 16;
          s.max_depth = depth;
          s.seed = 11 + seed;
          s.chains = 1024;
          s.bootstrap = 8192;
          auto r = render_scene(scene, 32, 32, s, on);
          const ChainStats& c = r.stats.chains;
          EXPECT_EQ(c.bootstrap, 8192u);
          EXPECT_NEAR(c.b, expect, 5.0 * c.b_stderr + 1e-3 * expect);
          EXPECT_EQ(c.mutations, s.samples);
          EXPECT_EQ(r.film->paths(Estimator::Camera), s.samples);
          EXPECT_EQ(c.counters.large_proposed + c.counters.small_proposed, s.samples);
          means.push_back(test::image_mean(*r.film).mean);
        }
        double m = 0, v = 0;
        for (double x : means) m += x / means.size();
        for (double x : means) v += (x - m) * (x - m) / (means.size() - 1);
        EXPECT_NEAR(m, expect, 5.0 * std::sqrt(v / means.size()) + 2e-3 * expect);
      }
}

// The same seed gives the same image on the same device, bit for bit (counter-based random
// numbers, no atomics); another seed another image.
TEST(Mlt, SameSeedSameImage) {
  Scene scene = builtin_scene("cornell-box");
  for (On on : {On::OpenCL, On::Native})
    for (const char* in : {"pssmlt", "mmlt"}) {
      SCOPED_TRACE(std::string(in) + " on " + test::on_name(on));
      RenderSettings s;
      s.integrator = &integrator_named(in);
      s.samples = 32 * 32 * 8;
      s.chains = 512;
      s.seed = 5;
      auto a = render_scene(scene, 32, 32, s, on), b = render_scene(scene, 32, 32, s, on);
      s.seed = 6;
      auto c = render_scene(scene, 32, 32, s, on);
      int differ_ab = 0, differ_ac = 0;
      for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
          const float4 pa = a.film->sum(x, y), pb = b.film->sum(x, y), pc = c.film->sum(x, y);
          differ_ab += pa.x != pb.x || pa.y != pb.y || pa.z != pb.z;
          differ_ac += pa.x != pc.x || pa.y != pc.y || pa.z != pc.z;
        }
      EXPECT_EQ(differ_ab, 0);
      EXPECT_GT(differ_ac, 32 * 32 / 2);
    }
}

// The chains' state and staging are sized by the chains and the path length, not by the image:
// the same at 64^2 and at 4096^2.
TEST(Mlt, ChainMemoryDoesNotGrowWithResolution) {
  Scene scene = builtin_scene("cornell-box");
  for (const char* in : {"pssmlt", "mmlt"}) {
    size_t sampling[2], staging[2];
    for (int i = 0; i < 2; ++i) {
      const int res = i == 0 ? 64 : 4096;
      RenderSettings s;
      s.integrator = &integrator_named(in);
      s.samples = 4096;
      s.chains = 4096;
      s.bootstrap = 4096;
      auto r = render_scene(scene, res, res, s);
      sampling[i] = r.stats.device.sampling_bytes;
      staging[i] = r.stats.device.staging_bytes;
    }
    EXPECT_EQ(sampling[0], sampling[1]) << in;
    EXPECT_EQ(staging[0], staging[1]) << in;
    EXPECT_LE(staging[0], kMaxStagingBytes) << in;
    const ChainPlan p = [&] {
      RenderSettings s;
      s.integrator = &integrator_named(in);
      s.samples = 4096;
      s.chains = 4096;
      return plan_chains(s, test::chain_integrator(in));
    }();
    // what a chain needs, counted here independently of its declaration (render/chain_state.cpp):
    // current and proposed primary samples and records, contribution, path length, 4 counters;
    // the bootstrap's batch of records (at most also its contributions and the start samples)
    const size_t per_chain = 2 * p.dims * sizeof(float) + 2 * p.records * sizeof(float4) + sizeof(float) +
                             sizeof(int32_t) + 4 * sizeof(uint32_t);
    const size_t batch = kBootstrapBatch;
    EXPECT_GE(sampling[0], 4096 * per_chain + batch * p.records * sizeof(float4)) << in;
    EXPECT_LE(sampling[0], 4096 * (per_chain + sizeof(uint64_t)) + batch * (p.records * sizeof(float4) + sizeof(float)))
        << in;
  }
}

// Settings the chains cannot run with are refused before anything renders.
TEST(Mlt, ImpossibleSettingsAreRefused) {
  RenderSettings s;
  s.integrator = &integrator_named("pssmlt");
  s.samples = 1 << 20;
  const ChainIntegrator& in = test::chain_integrator("pssmlt");
  s.max_depth = RF_MLT_MAX_DEPTH + 1;
  EXPECT_THROW(plan_chains(s, in), std::invalid_argument);
  s.max_depth = 6;
  s.chains = 1 << 20;  // 2 x 7 records x 16 B x 3 slots per chain: far beyond 16 MiB
  EXPECT_THROW(plan_chains(s, in), std::invalid_argument);
  s.chains = 0;
  s.large_step = 1.5f;
  EXPECT_THROW(plan_chains(s, in), std::invalid_argument);
  s.large_step = 0.3f;
  const ChainPlan p = plan_chains(s, in);
  EXPECT_EQ(p.chains, kDefaultChains);
  EXPECT_EQ(p.steps, (s.samples + p.chains - 1) / p.chains);
  EXPECT_LE(static_cast<uint64_t>(p.chains) * p.steps_per_pass * 2 * p.records * sizeof(float4) * 3, kMaxStagingBytes);
}

// A CPU device runs few chains, each for longer, several steps of each in one pass; a GPU
// many, one step each; a pass never outgrows its staging slot.
TEST(Mlt, ChainsAndPassesFitTheDevice) {
  RenderSettings s;
  s.samples = 1 << 22;
  DeviceDesc cpu, gpu;
  cpu.compute_units = 2;
  gpu.is_gpu = true;
  gpu.compute_units = 132;
  for (const char* name : {"pssmlt", "mmlt"}) {
    SCOPED_TRACE(name);
    s.integrator = &integrator_named(name);
    const ChainIntegrator& in = test::chain_integrator(name);
    const ChainPlan c = plan_chains(s, in, &cpu), g = plan_chains(s, in, &gpu);
    EXPECT_EQ(c.chains, 2 * kChainsPerCore);
    EXPECT_EQ(c.steps_per_pass, kPassMutations / c.chains);
    EXPECT_EQ(g.chains, kDefaultChains);
    EXPECT_EQ(g.steps_per_pass, 1u);
    s.max_depth = RF_MLT_MAX_DEPTH;  // pssmlt: 66 records per step of a chain
    for (const ChainPlan& p : {plan_chains(s, in, &cpu), plan_chains(s, in, &gpu)})
      EXPECT_LE(static_cast<uint64_t>(p.chains) * p.steps_per_pass * 2 * p.records * sizeof(float4) * 3,
                kMaxStagingBytes);
    s.max_depth = 6;
    // the default bootstrap: an eighth of the mutations, in items (MMLT: samples x lengths)
    s.samples = 1 << 16;
    const ChainPlan few = plan_chains(s, in, &cpu);
    const uint64_t items = s.samples / 8;  // 8192: above the chains, below kDefaultBootstrap
    EXPECT_EQ(few.bootstrap, in.mmlt() ? (items + 5) / 6 : items);
    s.samples = 1 << 22;
  }
}

// A chain's step is keyed by (seed, chain, step), not by the pass it runs in: renders whose
// passes hold 41 and 15 steps of every chain (3 and 8 staging slots at path length 32) give the
// same image up to the order of the film's float additions.
TEST(Mlt, ImageDoesNotDependOnThePassSplit) {
  Scene scene = builtin_scene("cornell-box");
  for (On on : {On::OpenCL, On::Native}) {
    SCOPED_TRACE(test::on_name(on));
    RenderSettings s;
    s.integrator = &integrator_named("pssmlt");
    s.samples = 32 * 32 * 16;
    s.chains = 128;
    s.max_depth = RF_MLT_MAX_DEPTH;
    s.seed = 3;
    s.staging_buffers = 3;
    auto a = render_scene(scene, 32, 32, s, on);
    s.staging_buffers = 8;
    auto b = render_scene(scene, 32, 32, s, on);
    EXPECT_EQ(a.stats.chains.steps_per_pass, 41u);
    EXPECT_EQ(b.stats.chains.steps_per_pass, 15u);
    double max_rel = 0, total = 0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        const float4 pa = a.film->sum(x, y), pb = b.film->sum(x, y);
        total += pa.x + pa.y + pa.z;
        const float ca[3] = {pa.x, pa.y, pa.z}, cb[3] = {pb.x, pb.y, pb.z};
        for (int k = 0; k < 3; ++k)
          if (ca[k] != cb[k])
            max_rel = std::max(max_rel, std::fabs(static_cast<double>(ca[k]) - cb[k]) / std::fabs(ca[k]));
      }
    EXPECT_GT(total, 0.0);
    EXPECT_LT(max_rel, 1e-4);
  }
}

// MMLT's chains per path length (equation MLT.5): all of them shared out, none to a length with
// no light, at least one to every length with some (a length without a chain would be missing
// from the image), in proportion to b_k above the floor of half an even share.
TEST(Mlt, ChainsAreSharedOverThePathLengths) {
  auto sum = [](const std::vector<uint32_t>& v) { return std::accumulate(v.begin(), v.end(), 0u); };
  const std::vector<uint32_t> even = share_chains({1, 1, 1, 1}, 128);
  EXPECT_EQ(even, (std::vector<uint32_t>{32, 32, 32, 32}));
  // b_k 0, 0.6, 0.3, 0.1, 1e-6 of the whole: each of the 4 lit lengths weighs at least 1/8, the
  // weights sum to at most 1.5, so each gets at least 128 / 12 chains; 0.6 and 0.3 keep their
  // proportion to each other
  const std::vector<uint32_t> n = share_chains({0, 0.6, 0.3, 0.1, 1e-6}, 128);
  EXPECT_EQ(sum(n), 128u);
  EXPECT_EQ(n[0], 0u);
  for (size_t k = 1; k < n.size(); ++k) EXPECT_GE(n[k], 128u / 12) << k;
  EXPECT_NEAR(static_cast<double>(n[1]) / n[2], 2.0, 0.1);
  // fewer chains than lit lengths: every chain used, one per length at most
  const std::vector<uint32_t> few = share_chains({0.5, 0.2, 0.2, 0.1}, 3);
  EXPECT_EQ(sum(few), 3u);
  for (uint32_t x : few) EXPECT_LE(x, 1u);
  EXPECT_EQ(sum(share_chains({0, 0, 0}, 16)), 0u);  // nothing lit: no chain starts
}
