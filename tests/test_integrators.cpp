// Light tracing and IBPT against path tracing, the furnace, a caustic, and accounting.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include "chi2.h"
#include "reference.h"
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
    rs.integrator = integrator;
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
      s.integrator = in;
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
    s.integrator = in;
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
  s.integrator = "lt";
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
  ref.integrator = "ibpt";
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
  s.integrator = "pt";
  double e_pt = region_mse(*render_scene(scene, w, h, s).film);
  s.integrator = "ibpt";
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
        s.integrator = in;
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
  s.integrator = "lt";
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
  s.integrator = "lt";
  auto a = render_scene(scene, kRes, kRes, s);
  s.integrator = "ibpt";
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
      s.integrator = in;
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

namespace {

// Relative MSE of a film against a reference: mean over pixels of (v - r)^2 / (r^2 + e^2),
// channel-averaged, with e a tenth of the reference's mean (the door scene is dark nearly
// everywhere; e keeps its darkest pixels from dominating).
double relative_mse(const MemoryFilm& f, const test::Reference& ref) {
  double mean = 0;
  const size_t n = static_cast<size_t>(ref.w) * ref.h;
  for (size_t i = 0; i < n; ++i) mean += (ref.rgb[3 * i] + ref.rgb[3 * i + 1] + ref.rgb[3 * i + 2]) / (3.0 * n);
  const double e2 = 0.01 * mean * mean;
  double acc = 0;
  for (int y = 0; y < ref.h; ++y)
    for (int x = 0; x < ref.w; ++x) {
      const float3 v = f.value(x, y);
      const float* r = &ref.rgb[3 * (static_cast<size_t>(y) * ref.w + x)];
      const double d = (v.x + v.y + v.z - r[0] - r[1] - r[2]) / 3.0, rr = (r[0] + r[1] + r[2]) / 3.0;
      acc += d * d / (rr * rr + e2);
    }
  return acc / static_cast<double>(n);
}

}  // namespace

// Veach's door (tests/scenes/door.xml: a room lit only by light that bounced in the next room
// and passed a 4 cm gap) against Mitsuba's path traced reference (262144 spp), at equal cost on
// the OpenCL device (PoCL in CI). There all four integrators run per-path kernels of one shape,
// so equal time compares the estimators. On the native device PT and IBPT now run as wavefronts
// with Embree packets and the Markov chains do not yet, so there the test would measure that
// difference (2026-12-24, a CI run of the wavefront commit on the native device: PT's error at
// equal time 1.00x PSSMLT's and 0.94x MMLT's, PSSMLT at 0.23x PT's rate against 0.43x on PoCL;
// on PoCL right after: 2.09x and 1.88x). The cost is set in PT samples, not seconds, so that
// the test asks the same of any machine: each integrator's rate relative to PT's is measured by
// short renders (the fastest of three interleaved rounds), and each gets the samples that take
// PT's budget of 1024 spp. Ten seeds each (six left IBPT's error only 1.12-1.22x MMLT's in
// three runs: their MMLT mean was 0.335 against 0.305 over 16 other seeds). What remains of the rates' noise is
// taken out by each render's own time: an integrator's error at PT's time is its mean relative
// MSE times its mean render time over PT's (the error of an estimator falls as 1 / time; the
// probes keep the correction small).
// Asserted: every integrator agrees with the reference (the parity tests' chi-square over 8x8
// blocks, the variance from the spread of the seeds and the reference's spp, a 1 % floor; bound
// twice the 0.001 quantile: with the variance from 10 runs each term is F(1, 9), mean 1.3), and
// PSSMLT's and MMLT's errors at PT's time are below PT's and IBPT's. Measured on this machine
// (2026-12-22, `rayfilm render tests/scenes/door.xml --time 3.6`, about PT's 1024 spp, 16 seeds):
// PT 0.391 (0.368-0.448), IBPT 0.384 (0.359-0.419), PSSMLT 0.284 (0.259-0.310, 8 seeds), MMLT
// 0.305 (0.249-0.367). At 256 PT spp MMLT's spread over seeds (0.64 to 1.70, stop 24) was too
// wide for six seeds: its chains had about 6700 steps each.
TEST(Integrators, DoorSceneAtEqualTime) {
  const std::string dir = std::string(RF_SOURCE_DIR) + "/tests/";
  const Scene scene = load_mitsuba_xml(dir + "scenes/door.xml");
  const test::Reference ref = test::read_exr(dir + "data/mitsuba/door.exr");
  ASSERT_EQ(scene.default_width, ref.w);
  ASSERT_EQ(scene.default_height, ref.h);
  constexpr int kBlock = 8, kSeeds = 10;
  constexpr double kReferenceSpp = 262144;  // scripts/render_mitsuba_refs.py, refs.json
  const int bx = ref.w / kBlock, by = ref.h / kBlock, nb = bx * by;
  std::vector<double> ref_blocks(nb, 0.0);
  for (int y = 0; y < by * kBlock; ++y)
    for (int x = 0; x < bx * kBlock; ++x) {
      const float* p = &ref.rgb[3 * (static_cast<size_t>(y) * ref.w + x)];
      ref_blocks[(y / kBlock) * bx + x / kBlock] += (p[0] + p[1] + p[2]) / (3.0 * kBlock * kBlock);
    }
  constexpr uint64_t kBudgetSpp = 1024;  // PT samples per pixel: the cost every integrator gets
  const uint64_t pixels = static_cast<uint64_t>(ref.w) * ref.h;
  // samples (mutations) per second: the fastest of three interleaved rounds, the one least
  // disturbed by whatever else the machine runs (the first round also pays any start-up)
  std::map<std::string, double> rate;
  for (int round = 0; round < 3; ++round)
    for (const char* in : {"pt", "ibpt", "pssmlt", "mmlt"}) {
      RenderSettings s;
      s.integrator = in;
      s.max_depth = scene.hints.max_depth;
      s.rr_depth = scene.hints.rr_depth;
      s.samples = pixels * 32;
      s.seed = 1;
      const auto probe = render_scene(scene, ref.w, ref.h, s, test::On::OpenCL);
      rate[in] = std::max(rate[in], static_cast<double>(s.samples) / std::max(probe.stats.seconds, 1e-3));
    }
  // the renders interleaved, seed by seed, so that a slow moment of the machine falls on all four
  std::map<std::string, double> err, seconds;
  std::map<std::string, std::vector<std::vector<double>>> runs;
  std::map<std::string, uint64_t> samples;
  for (const char* in : {"pt", "ibpt", "pssmlt", "mmlt"})
    samples[in] = static_cast<uint64_t>(static_cast<double>(pixels * kBudgetSpp) * rate[in] / rate["pt"]);
  for (int seed = 0; seed < kSeeds; ++seed)
    for (const char* in : {"pt", "ibpt", "pssmlt", "mmlt"}) {
      RenderSettings s;
      s.integrator = in;
      s.max_depth = scene.hints.max_depth;
      s.rr_depth = scene.hints.rr_depth;
      s.samples = samples[in];
      s.seed = 20 + seed;
      const auto r = render_scene(scene, ref.w, ref.h, s, test::On::OpenCL);
      err[in] += relative_mse(*r.film, ref) / kSeeds;
      seconds[in] += r.stats.seconds / kSeeds;
      runs[in].push_back(std::vector<double>(nb, 0.0));
      for (int y = 0; y < by * kBlock; ++y)
        for (int x = 0; x < bx * kBlock; ++x) {
          const float3 v = r.film->value(x, y);
          runs[in].back()[(y / kBlock) * bx + x / kBlock] += (v.x + v.y + v.z) / (3.0 * kBlock * kBlock);
        }
    }
  for (const char* in : {"pt", "ibpt", "pssmlt", "mmlt"}) {
    SCOPED_TRACE(in);
    double stat = 0;
    for (int k = 0; k < nb; ++k) {
      double mean = 0, var = 0;
      for (auto& r : runs[in]) mean += r[k] / kSeeds;
      for (auto& r : runs[in]) var += (r[k] - mean) * (r[k] - mean) / (kSeeds - 1);
      const double spp = static_cast<double>(samples[in]) / static_cast<double>(pixels);
      const double d = mean - ref_blocks[k];
      stat += d * d / (var / kSeeds + var * spp / kReferenceSpp + 1e-4 * ref_blocks[k] * ref_blocks[k] + 1e-12);
    }
    EXPECT_LT(stat, 2.0 * test::chi2_quantile(0.001, nb));
    RecordProperty(std::string("door_relmse_") + in, std::to_string(err[in]));
    std::printf(
        "door %s: relative MSE %.4g at the cost of %llu PT spp (%.3g M samples, %.2fx PT's rate, %.2f s), chi2 "
        "%.1f over %d blocks\n",
        in, err[in], static_cast<unsigned long long>(kBudgetSpp), samples[in] * 1e-6, rate[in] / rate["pt"],
        seconds[in], stat, nb);
  }
  // the error each would have in PT's time
  std::map<std::string, double> at_pt_time;
  for (const auto& [in, e] : err) at_pt_time[in] = e * seconds[in] / seconds["pt"];
  for (const char* mlt : {"pssmlt", "mmlt"})
    for (const char* other : {"pt", "ibpt"}) {
      const double factor = at_pt_time[other] / at_pt_time[mlt];
      RecordProperty(std::string("door_") + other + "_over_" + mlt, std::to_string(factor));
      std::printf("door: %s's error at equal time is %.3gx %s's\n", other, factor, mlt);
      EXPECT_LT(at_pt_time[mlt], at_pt_time[other]) << mlt << " against " << other;
    }
}
