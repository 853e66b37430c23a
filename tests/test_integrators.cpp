// Light tracing and IBPT against path tracing, the furnace, a caustic, and accounting.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include "chi2.h"
#include "scene/mitsuba_xml.h"
#include "shared/rf_lt.h"
#include "test_util.h"

using namespace rf;
using rf::test::render_scene;

namespace {

constexpr int kRes = 32, kBlock = 8, kBlocks = (kRes / kBlock) * (kRes / kBlock);

// Block means (channel-averaged) of a film.
std::vector<double> blocks(const MemoryFilm& f) {
  std::vector<double> b(kBlocks, 0.0);
  for (int y = 0; y < f.height(); ++y)
    for (int x = 0; x < f.width(); ++x) {
      float3 v = f.value(x, y);
      b[(y / kBlock) * (kRes / kBlock) + x / kBlock] += (v.x + v.y + v.z) / (3.0 * kBlock * kBlock);
    }
  return b;
}

struct Estimate {
  std::vector<double> mean, var_of_mean;         // per block, over independent seeds
  double image_mean = 0, image_var_of_mean = 0;  // of the whole image, over the seeds
};

Estimate estimate(const Scene& scene, const std::string& integrator, uint64_t samples, int seeds, int depth,
                  test::On on = test::On::OpenCL, uint32_t chains = 0) {
  Estimate e{std::vector<double>(kBlocks, 0.0), std::vector<double>(kBlocks, 0.0)};
  std::vector<std::vector<double>> runs;
  for (int s = 0; s < seeds; ++s) {
    RenderSettings rs;
    rs.integrator = &integrator_named(integrator);
    rs.samples = samples;
    rs.seed = 100 + s;
    rs.max_depth = depth;
    rs.chains = chains;
    runs.push_back(blocks(*render_scene(scene, kRes, kRes, rs, on).film));
  }
  for (int b = 0; b < kBlocks; ++b) {
    for (auto& r : runs) e.mean[b] += r[b] / seeds;
    double v = 0;
    for (auto& r : runs) v += (r[b] - e.mean[b]) * (r[b] - e.mean[b]);
    e.var_of_mean[b] = v / (seeds - 1) / seeds;
  }
  std::vector<double> image(runs.size(), 0.0);
  for (size_t r = 0; r < runs.size(); ++r)
    for (double x : runs[r]) image[r] += x / kBlocks;
  for (double x : image) e.image_mean += x / seeds;
  for (double x : image) e.image_var_of_mean += (x - e.image_mean) * (x - e.image_mean) / (seeds - 1) / seeds;
  return e;
}

}  // namespace

// PT, LT and IBPT estimate the same image: the differences between each pair shrink as the
// sample count grows, and at the higher count they are within the noise: the statistic
// sum over blocks of diff^2 / (var_a + var_b) is below twice the chi-square 0.999 quantile
// with one degree of freedom per block (twice: the variances come from 8 seeds only).
TEST(Integrators, PtLtAndIbptConvergeToTheSameImage) {
  Scene scene = builtin_scene("cornell-box");
  const int seeds = 8, depth = 4;
  const uint64_t low = kRes * kRes * 32, high = low * 8;
  std::map<std::string, Estimate> lo, hi;
  for (const char* in : {"pt", "lt", "ibpt"}) {
    lo[in] = estimate(scene, in, low, seeds, depth);
    hi[in] = estimate(scene, in, high, seeds, depth);
  }
  const double threshold = 2.0 * rf::test::chi2_quantile(0.001, kBlocks);
  for (auto [a, b] : {std::pair{"pt", "lt"}, {"pt", "ibpt"}, {"lt", "ibpt"}}) {
    double stat = 0, rms_lo = 0, rms_hi = 0;
    for (int k = 0; k < kBlocks; ++k) {
      double dl = lo[a].mean[k] - lo[b].mean[k], dh = hi[a].mean[k] - hi[b].mean[k];
      rms_lo += dl * dl / kBlocks;
      rms_hi += dh * dh / kBlocks;
      stat += dh * dh / (hi[a].var_of_mean[k] + hi[b].var_of_mean[k]);
    }
    rms_lo = std::sqrt(rms_lo);
    rms_hi = std::sqrt(rms_hi);
    EXPECT_LT(stat, threshold) << a << " vs " << b;
    // 8x the samples: noise falls by sqrt(8) = 2.8; a bias would not fall at all.
    EXPECT_LT(rms_hi, 0.6 * rms_lo) << a << " vs " << b << ": rms " << rms_lo << " -> " << rms_hi;
  }
}

// PSSMLT and MMLT converge to IBPT's image, on the Cornell box and the glass box, on both
// devices. The variance of each block comes from the spread of 8 independent renders (a
// Markov chain correlates the pixels of one render, not those of renders with different
// seeds); the statistic is the test's above, sum over blocks of diff^2 / (var_a + var_b),
// below twice the chi-square 0.999 quantile, at both counts (1024 chains of 32 and of 128
// steps). Unlike for independent samples the noise of short chains does not fall as
// 1/sqrt(N) (measured with 32 and 256 steps: 1.2-2.2x lower for 8x the mutations), so no rate
// is asserted; the image means agree within 4 standard errors of their difference.
TEST(Integrators, PssmltAndMmltConvergeToIbpt) {
  const int seeds = 8, depth = 4;
  const uint64_t low = kRes * kRes * 32, high = low * 4;
  struct Case {
    const char* scene;
    test::On on;
  };
  for (Case c : {Case{"cornell-box", test::On::OpenCL}, Case{"cornell-glass", test::On::OpenCL},
                 Case{"cornell-box", test::On::Native}}) {
    Scene scene = builtin_scene(c.scene);
    const Estimate ref = estimate(scene, "ibpt", high, seeds, depth, c.on);
    const double threshold = 2.0 * rf::test::chi2_quantile(0.001, kBlocks);
    for (const char* in : {"pssmlt", "mmlt"})
      for (uint64_t n : {low, high}) {
        SCOPED_TRACE(std::string(in) + " on " + c.scene + ", " + test::on_name(c.on) + ", " + std::to_string(n));
        const Estimate e = estimate(scene, in, n, seeds, depth, c.on, 1024);
        double stat = 0;
        for (int k = 0; k < kBlocks; ++k) {
          const double d = e.mean[k] - ref.mean[k];
          stat += d * d / (e.var_of_mean[k] + ref.var_of_mean[k]);
        }
        RecordProperty(
            std::string("mlt_chi2_") + c.scene + "_" + in + "_" + test::on_name(c.on) + "_" + std::to_string(n),
            std::to_string(stat));
        EXPECT_LT(stat, threshold);
        EXPECT_NEAR(e.image_mean, ref.image_mean, 4.0 * std::sqrt(e.image_var_of_mean + ref.image_var_of_mean));
      }
  }
}

// The furnace's analytic radiance holds for the light tracer and IBPT too.
TEST(Integrators, FurnaceIsExactForLtAndIbpt) {
  const float a = 0.5f;
  Scene scene = furnace_scene(a, 1.0f);
  for (const char* in : {"lt", "ibpt"})
    for (int depth : {1, 2, 5}) {
      RenderSettings s;
      s.integrator = &integrator_named(in);
      s.samples = 64 * 64 * 16;
      s.max_depth = depth;
      auto r = render_scene(scene, 64, 64, s);
      auto [mean, se] = rf::test::image_mean(*r.film);
      double expect = (1.0 - std::pow(a, depth)) / (1.0 - a);
      EXPECT_NEAR(mean, expect, 5.0 * se + 1e-3) << in << " depth " << depth;
    }
}

// Unlimited depth (Mitsuba's max_depth -1) with Russian roulette converges to the furnace's
// infinite series Le / (1 - a), and the light pass runs only the bounces its paths use: each
// batch ends its bounce kernels (one behind the alive flags) once its last path has ended.
TEST(Integrators, UnlimitedDepthCostsOnlyTheBouncesPathsUse) {
  const float a = 0.5f;
  Scene scene = furnace_scene(a, 1.0f);
  for (const char* in : {"pt", "lt", "ibpt"}) {
    RenderSettings s;
    s.integrator = &integrator_named(in);
    s.samples = 64 * 64 * 16;
    s.batch = 16384;
    s.max_depth = kUnlimitedDepth;
    s.rr_depth = 2;
    auto r = render_scene(scene, 64, 64, s);
    auto [mean, se] = rf::test::image_mean(*r.film);
    EXPECT_NEAR(mean, 1.0 / (1.0 - a), 5.0 * se + 2e-3) << in;
    if (std::string(in) != "pt") {
      ASSERT_EQ(r.stats.batches, 4u);
      // roulette ends every path within a few dozen bounces (survival at most a per bounce)
      EXPECT_LT(r.stats.light_bounces, 4u * 64u) << in;
      EXPECT_GT(r.stats.light_bounces, 4u * 5u) << in;
      const uint64_t camera_records = std::string(in) == "ibpt" ? s.samples : 0;
      EXPECT_EQ(r.stats.pipeline.records, uint64_t{16384} * r.stats.light_bounces + camera_records)
          << "a record slot per path per bounce run";
    }
  }
  // and a finite depth never runs more bounces than it allows
  RenderSettings s;
  s.integrator = &integrator_named("lt");
  s.samples = 64 * 64 * 4;
  s.batch = 16384;
  s.max_depth = 5;
  auto r = render_scene(scene, 64, 64, s);
  EXPECT_EQ(r.stats.light_bounces, r.stats.batches * 5);
}

// A caustic (light -> glass -> diffuse floor -> camera) is what light paths are for: at
// equal samples IBPT's error there is far below PT's.
TEST(Integrators, IbptBeatsPtOnTheCaustic) {
  Scene scene = builtin_scene("cornell-glass");
  const int w = 64, h = 64;
  RenderSettings ref;
  ref.integrator = &integrator_named("ibpt");
  ref.samples = static_cast<uint64_t>(w) * h * 1024;
  ref.seed = 999;
  auto reference = render_scene(scene, w, h, ref);
  // The caustic: the floor pixels below the sphere (found from the reference: brightest
  // floor region, rows 50-57, columns 24-40 at 64x64).
  auto region_mse = [&](const MemoryFilm& f) {
    double acc = 0;
    int n = 0;
    for (int y = 50; y < 58; ++y)
      for (int x = 24; x < 40; ++x) {
        float3 p = f.value(x, y), q = reference.film->value(x, y);
        acc += ((p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y) + (p.z - q.z) * (p.z - q.z)) / 3.0;
        ++n;
      }
    return acc / n;
  };
  double caustic = 0;
  for (int y = 50; y < 58; ++y)
    for (int x = 24; x < 40; ++x) caustic += luminance(reference.film->value(x, y)) / (8.0 * 16.0);
  double floor_lum = 0;
  for (int y = 50; y < 58; ++y)
    for (int x = 2; x < 10; ++x) floor_lum += luminance(reference.film->value(x, y)) / 64.0;
  EXPECT_GT(caustic, 2.0 * floor_lum) << "the region is not the caustic";
  RenderSettings s;
  s.samples = static_cast<uint64_t>(w) * h * 32;
  s.seed = 5;
  s.integrator = &integrator_named("pt");
  double e_pt = region_mse(*render_scene(scene, w, h, s).film);
  s.integrator = &integrator_named("ibpt");
  double e_ibpt = region_mse(*render_scene(scene, w, h, s).film);
  RecordProperty("caustic_mse_ratio_pt_over_ibpt", std::to_string(e_pt / e_ibpt));
  EXPECT_GT(e_pt / e_ibpt, 5.0) << "pt " << e_pt << " ibpt " << e_ibpt;
}

// Every light path and every record is counted once, for any batch and ring size.
TEST(Integrators, LightPathAccounting) {
  Scene scene = builtin_scene("cornell-box");
  const uint64_t samples = 50001;
  for (const char* in : {"lt", "ibpt"})
    for (int slots : {1, 3})
      for (uint32_t batch : {777u, 65536u}) {
        RenderSettings s;
        s.integrator = &integrator_named(in);
        s.samples = samples;
        s.batch = batch;
        s.staging_buffers = slots;
        s.max_depth = 3;
        auto r = render_scene(scene, 40, 30, s);
        SCOPED_TRACE(std::string(in) + " slots " + std::to_string(slots) + " batch " + std::to_string(batch));
        const bool ibpt = std::string(in) == "ibpt";
        EXPECT_EQ(r.film->paths(Estimator::Light), samples);
        EXPECT_EQ(r.film->paths(Estimator::Camera), ibpt ? samples : 0u);
        const PipelineStats& p = r.stats.pipeline;
        EXPECT_EQ(p.records, samples * (3 + (ibpt ? 1 : 0)));  // a slot per path per bounce (+ camera)
        EXPECT_EQ(p.film.added + p.film.empty + p.film.zero + p.film.rejected_coords + p.film.rejected_nonfinite,
                  p.records);
        EXPECT_EQ(p.film.rejected_coords + p.film.rejected_nonfinite, 0u);  // outside: never written
        EXPECT_GT(p.film.added, samples / 2);
      }
}

// The light pass on the device equals the same shared code run on the host.
TEST(Integrators, LightTracerDeviceMatchesHost) {
  Scene scene = builtin_scene("cornell-teapot");
  const int w = 32, h = 32;
  RenderSettings s;
  s.integrator = &integrator_named("lt");
  s.samples = w * h * 16;
  s.seed = 4;
  s.max_depth = 4;
  auto dev = render_scene(scene, w, h, s);
  CompiledScene cs = compile_scene(scene);
  RfCamera cam = make_camera(scene.camera, w, h, scene.filter);
  RfSceneView sc = host_view(cs);
  MemoryFilm host(w, h);
  for (uint64_t i = 0; i < s.samples; ++i) {
    RfLightPath st;
    float4 rec = lt_start(&sc, &cam, i, s.seed, 0, s.max_depth, 0, &st);
    host.contribute(&rec, 1);
    for (int b = 1; b < s.max_depth; ++b) {
      rec = lt_bounce(&sc, &cam, s.seed, 0, s.max_depth, s.rr_depth, 0, &st);
      host.contribute(&rec, 1);
    }
  }
  host.add_paths(Estimator::Light, s.samples);
  double diff = 0, level = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float3 a = host.value(x, y), b = dev.film->value(x, y);
      diff += (a.x - b.x) * (a.x - b.x) / (w * h);
      level += a.x / (w * h);
    }
  EXPECT_GT(level, 0.01);
  EXPECT_LT(diff, 1e-4 * level * level) << "mse " << diff;
}

// Light tracing cannot reach camera paths whose first vertex is specular (the glass sphere
// seen directly: the pinhole cannot be hit by chance and a delta vertex cannot connect to
// it). Everywhere else it must agree with IBPT, which has all three strategies.
TEST(Integrators, LightTracingMissesOnlySpecularFirstVertices) {
  Scene scene = builtin_scene("cornell-glass");
  CompiledScene cs = compile_scene(scene);
  RfCamera cam = make_camera(scene.camera, kRes, kRes, scene.filter);
  RfSceneView sc = host_view(cs);
  // Blocks any of whose pixels (at 4x4 sub-positions) sees the glass directly.
  std::vector<int> glass_block(kBlocks, 0);
  std::vector<int> glass_pixel(kRes * kRes, 0);
  for (int y = 0; y < kRes; ++y)
    for (int x = 0; x < kRes; ++x)
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
          RfHit h =
              scene_intersect(&sc, f4_xyz(cam.pos), camera_direction(&cam, x + (sx + 0.5f) / 4, y + (sy + 0.5f) / 4));
          if (h.tri >= 0 && cs.materials[tri_material(cs.tris[h.tri])].type == RF_MAT_GLASS) {
            glass_block[(y / kBlock) * (kRes / kBlock) + x / kBlock] = 1;
            glass_pixel[y * kRes + x] = 1;
          }
        }
  int free_blocks = 0;
  for (int g : glass_block) free_blocks += !g;
  ASSERT_GE(free_blocks, 8);
  const uint64_t n = kRes * kRes * 256;
  Estimate lt = estimate(scene, "lt", n, 8, 5), ib = estimate(scene, "ibpt", n, 8, 5);
  double stat = 0;
  for (int k = 0; k < kBlocks; ++k)
    if (!glass_block[k]) {
      double d = lt.mean[k] - ib.mean[k];
      stat += d * d / (lt.var_of_mean[k] + ib.var_of_mean[k]);
    }
  EXPECT_LT(stat, 2.0 * rf::test::chi2_quantile(0.001, free_blocks));
  // Where the glass is seen directly, light tracing has only what passes around it.
  RenderSettings s;
  s.samples = n;
  s.max_depth = 5;
  s.integrator = &integrator_named("lt");
  auto a = render_scene(scene, kRes, kRes, s);
  s.integrator = &integrator_named("ibpt");
  auto b = render_scene(scene, kRes, kRes, s);
  double sum_lt = 0, sum_ib = 0;
  for (int i = 0; i < kRes * kRes; ++i)
    if (glass_pixel[i]) {
      sum_lt += luminance(a.film->value(i % kRes, i / kRes));
      sum_ib += luminance(b.film->value(i % kRes, i / kRes));
    }
  EXPECT_LT(sum_lt, 0.5 * sum_ib);
}

// A point light of intensity I at the centre of a closed diffuse sphere of radius R and albedo
// a, seen from the centre: the radiance is a I / (pi R^2) after one bounce and, since a sphere
// spreads uniform diffuse light uniformly, a I / (pi R^2 (1 - a)) with every bounce. All three
// integrators must give it (the point light is a delta: only NEE and light paths reach it).
TEST(Integrators, PointLightInASphereIsExact) {
  const std::string path = ::testing::TempDir() + "/rf_point_sphere.xml";
  std::ofstream(path) << R"(<scene version="3.0.0">
  <sensor type="perspective"><float name="fov" value="60"/>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="32"/></film></sensor>
  <emitter type="point"><point name="position" x="0" y="0" z="0"/><rgb name="intensity" value="2"/></emitter>
  <shape type="sphere"><float name="radius" value="2"/><boolean name="flip_normals" value="true"/>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></shape>
</scene>)";
  Scene scene = load_mitsuba_xml(path);
  const double a = 0.5, I = 2.0, R = 2.0;
  for (const char* in : {"pt", "lt", "ibpt"})
    for (int depth : {2, 1000}) {
      RenderSettings s;
      s.integrator = &integrator_named(in);
      s.samples = 32 * 32 * 64;
      s.max_depth = depth;
      s.rr_depth = depth > 2 ? 2 : 1 << 30;
      auto r = render_scene(scene, 32, 32, s);
      double sum = 0, sum2 = 0;
      for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
          double v = r.film->value(x, y).y;
          sum += v, sum2 += v * v;
        }
      const double n = 32.0 * 32.0, mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
      double expect = a * I / (RF_PI * R * R) / (depth > 2 ? 1.0 - a : 1.0);
      // 5 standard errors, plus 0.5 % for the tessellated sphere (its faces sit inside radius R)
      EXPECT_NEAR(mean, expect, 5.0 * se + 0.005 * expect) << in << " depth " << depth;
    }
}
