// Rendering end to end on the device: pipeline accounting, film modes, the furnace's
// analytic answer, and the image-sampling claims.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/markov.h"
#include "shared/rf_camera.h"
#include "shared/rf_pt.h"
#include "test_util.h"

using namespace rf;
using rf::test::image_mean;
using rf::test::mean_value;
using rf::test::MeanAndError;
using rf::test::render_scene;

namespace {

double mse(const MemoryFilm& a, const MemoryFilm& b) {
  double acc = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      float3 p = a.value(x, y), q = b.value(x, y);
      acc += (p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y) + (p.z - q.z) * (p.z - q.z);
    }
  return acc / (3.0 * a.width() * a.height());
}

double max_rel_diff(const MemoryFilm& a, const MemoryFilm& b) {
  double m = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      float4 p = a.sum(x, y), q = b.sum(x, y);
      for (float d : {p.x - q.x, p.y - q.y, p.z - q.z})
        m = std::max(m, std::fabs(d) / (1e-3 + std::fabs(p.x + p.y + p.z)));
    }
  return m;
}

}  // namespace

// Every sample is accounted for exactly once, whatever the ring size, the batch size (also
// sizes that do not divide the count), the transfer mode and the device.
TEST(Pipeline, EverySampleIsCountedOnce) {
  Scene scene = builtin_scene("cornell-box");
  const uint64_t samples = 100003;
  const std::pair<test::On, TransferMode> devices[] = {{test::On::OpenCL, TransferMode::Map},
                                                       {test::On::OpenCL, TransferMode::Copy},
                                                       {test::On::Native, TransferMode::Auto}};
  for (auto [on, tm] : devices)
    for (int slots : {1, 2, 3})
      for (uint32_t batch : {999u, 4096u, 65536u}) {
        RenderSettings s;
        s.samples = samples;
        s.batch = batch;
        s.staging_buffers = slots;
        s.transfer = tm;
        s.max_depth = 2;
        auto r = render_scene(scene, 40, 30, s, on);
        const PipelineStats& p = r.stats.pipeline;
        SCOPED_TRACE(std::string(test::on_name(on)) + " " + transfer_mode_name(tm) + " slots " + std::to_string(slots) +
                     " batch " + std::to_string(batch));
        EXPECT_EQ(r.film->paths(Estimator::Camera), samples);
        EXPECT_EQ(p.records, samples);
        EXPECT_EQ(p.film.added + p.film.empty + p.film.zero + p.film.rejected_coords + p.film.rejected_nonfinite,
                  samples);
        EXPECT_EQ(p.film.rejected_coords + p.film.rejected_nonfinite, 0u);
        EXPECT_EQ(r.stats.batches,
                  (samples + std::min<uint64_t>(batch, samples) - 1) / std::min<uint64_t>(batch, samples));
        EXPECT_GT(p.film.added, samples / 2);
      }
}

// A render stopped at a batch boundary (an interrupt, a time budget) holds exactly the batches
// it did: its film equals, bit for bit, that of a render asked for those samples alone, for
// every integrator and device (the Markov chains with their bootstrap and chains fixed).
TEST(Pipeline, StoppedRenderEqualsTheRenderOfItsSamples) {
  Scene scene = builtin_scene("cornell-box");
  for (test::On on : {test::On::OpenCL, test::On::Native})
    for (const char* in : {"pt", "lt", "ibpt", "pssmlt", "mmlt"}) {
      SCOPED_TRACE(std::string(in) + " on " + test::on_name(on));
      const bool chains = std::string(in) == "pssmlt" || std::string(in) == "mmlt";
      RenderSettings s;
      s.integrator = &integrator_named(in);
      s.samples = 1 << 22;
      s.batch = chains ? 0 : 4096;
      s.chains = 256;
      s.bootstrap = 4096;
      s.max_depth = 4;
      int calls = 0;
      // the chains' bootstrap asks once per batch of kBootstrapBatch items: pssmlt 4096, mmlt 4096 x 4 lengths
      const int boot =
          chains
              ? static_cast<int>((4096 * (std::string(in) == "mmlt" ? 4 : 1) + kBootstrapBatch - 1) / kBootstrapBatch)
              : 0;
      const int allowed = 3 + boot;
      s.stop = [&calls, allowed] { return ++calls > allowed; };
      auto stopped = render_scene(scene, 32, 32, s, on);
      EXPECT_TRUE(stopped.stats.stopped);
      const uint64_t done = stopped.stats.samples;
      EXPECT_EQ(done, chains ? 3ull * 256 * (kPassMutations / 256) : 3ull * 4096);
      s.stop = nullptr;
      s.samples = done;
      auto whole = render_scene(scene, 32, 32, s, on);
      EXPECT_FALSE(whole.stats.stopped);
      EXPECT_EQ(whole.stats.samples, done);
      for (Estimator e : {Estimator::Camera, Estimator::Light}) EXPECT_EQ(stopped.film->paths(e), whole.film->paths(e));
      int differ = 0;
      for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
          const float4 a = stopped.film->sum(x, y), b = whole.film->sum(x, y);
          differ += a.x != b.x || a.y != b.y || a.z != b.z;
        }
      EXPECT_EQ(differ, 0);
      EXPECT_GT(test::mean_value(*stopped.film), 0.0);
    }
}

TEST(Pipeline, CopyAndMapTransfersGiveTheSameImage) {
  Scene scene = builtin_scene("cornell-box");
  RenderSettings s;
  s.samples = 64 * 64 * 8;
  s.batch = 5000;
  s.transfer = TransferMode::Map;
  auto a = render_scene(scene, 64, 64, s);
  s.transfer = TransferMode::Copy;
  auto b = render_scene(scene, 64, 64, s);
  EXPECT_EQ(max_rel_diff(*a.film, *b.film), 0.0);  // same records, same order: identical sums
}

TEST(Pipeline, HostDeviceAndDiscardFilmsAgree) {
  for (test::On on : {test::On::OpenCL, test::On::Native})
    for (const char* in : {"pt", "pssmlt"}) {  // the chains' steps go through the same record stream
      SCOPED_TRACE(std::string(in) + " on " + test::on_name(on));
      Scene scene = builtin_scene("cornell-box");
      RenderSettings s;
      s.integrator = &integrator_named(in);
      s.samples = 64 * 64 * 8;
      s.batch = std::string(in) == "pt" ? 8192 : 0;  // chains set their own passes
      s.chains = std::string(in) == "pt" ? 0 : 1024;
      s.film = FilmMode::Host;
      auto host = render_scene(scene, 64, 64, s, on);
      s.film = FilmMode::Device;
      auto dev = render_scene(scene, 64, 64, s, on);
      s.film = FilmMode::Discard;
      auto dis = render_scene(scene, 64, 64, s, on);
      // The device adds with atomics in any order: equal up to float rounding of the sums.
      EXPECT_LT(max_rel_diff(*host.film, *dev.film), 1e-4);
      EXPECT_GT(mean_value(*host.film), 0.01);
      EXPECT_EQ(dev.film->paths(Estimator::Camera), s.samples);
      EXPECT_EQ(dis.film->paths(Estimator::Camera), s.samples);
      EXPECT_EQ(mean_value(*dis.film), 0.0);
      EXPECT_GT(dev.stats.device.device_film_bytes, 0u);
    }
}

TEST(Pipeline, MortonOrderChangesOnlyTheOrderOfAdditions) {
  for (test::On on : {test::On::OpenCL, test::On::Native}) {
    SCOPED_TRACE(test::on_name(on));
    Scene scene = builtin_scene("cornell-teapot");
    RenderSettings s;
    s.samples = 48 * 48 * 8;
    s.morton = true;
    auto sorted = render_scene(scene, 48, 48, s, on);
    s.morton = false;
    auto plain = render_scene(scene, 48, 48, s, on);
    EXPECT_LT(max_rel_diff(*sorted.film, *plain.film), 1e-4);
  }
}

TEST(Pipeline, StagingMemoryDoesNotGrowWithResolution) {
  for (test::On on : {test::On::OpenCL, test::On::Native}) {
    SCOPED_TRACE(test::on_name(on));
    Scene scene = builtin_scene("cornell-box");
    RenderSettings s;
    s.samples = 300000;
    s.max_depth = 1;
    auto small = render_scene(scene, 64, 64, s, on);
    auto large = render_scene(scene, 8192, 8192, s, on);
    EXPECT_EQ(small.stats.device.staging_bytes, large.stats.device.staging_bytes);
    EXPECT_EQ(small.stats.device.sampling_bytes, large.stats.device.sampling_bytes);
    EXPECT_LE(small.stats.device.staging_bytes, kMaxStagingBytes);
    EXPECT_EQ(large.film->paths(Estimator::Camera), s.samples);
  }
}

// A closed box, every surface diffuse with albedo a and emitting Le: the radiance everywhere
// is Le * (1 + a + ... + a^(D-1)) for paths of at most D segments, Le / (1 - a) without limit.
TEST(Physics, FurnaceMatchesTheAnalyticRadiance) {
  for (test::On on : {test::On::OpenCL, test::On::Native}) {
    SCOPED_TRACE(test::on_name(on));
    const float a = 0.5f, le = 1.0f;
    Scene scene = furnace_scene(a, le);
    for (int depth : {1, 2, 6}) {
      RenderSettings s;
      s.samples = 64 * 64 * 16;
      s.max_depth = depth;
      auto r = render_scene(scene, 64, 64, s, on);
      MeanAndError m = image_mean(*r.film);
      double expect = le * (1.0 - std::pow(a, depth)) / (1.0 - a);
      // 5 standard errors plus float slack; a missing or doubled strategy is off by >= a^k.
      EXPECT_NEAR(m.mean, expect, 5.0 * m.stderr_ + 1e-4) << "depth " << depth;
    }
    RenderSettings s;
    s.samples = 64 * 64 * 16;
    s.max_depth = 1000;
    s.rr_depth = 2;  // Russian roulette keeps the infinite sum unbiased
    auto r = render_scene(scene, 64, 64, s, on);
    MeanAndError m = image_mean(*r.film);
    EXPECT_NEAR(m.mean, le / (1.0 - a), 5.0 * m.stderr_ + 1e-4);
  }
}

TEST(Physics, DeviceMatchesTheHostReferenceIntegrator) {
  for (test::On on : {test::On::OpenCL, test::On::Native}) {
    SCOPED_TRACE(test::on_name(on));
    Scene scene = builtin_scene("cornell-teapot");
    const int w = 32, h = 32;
    RenderSettings s;
    s.samples = w * h * 16;
    s.seed = 3;
    auto dev = render_scene(scene, w, h, s, on);
    // The same samples through the same shared code compiled for the host.
    CompiledScene cs = compile_scene(scene);
    RfCamera cam = make_camera(scene.camera, w, h, scene.filter);
    RfSceneView sc = host_view(cs);
    MemoryFilm host(w, h);
    for (uint64_t i = 0; i < s.samples; ++i) {
      float4 rec = pt_sample(&sc, &cam, i, s.seed, 0, s.max_depth, s.rr_depth, 0, 0);
      host.contribute(&rec, 1);
    }
    host.add_paths(Estimator::Camera, s.samples);
    // Float differences (FMA, sqrt) can send a rare path elsewhere; the images must agree to
    // well below their noise.
    double diff = mse(host, *dev.film), level = mean_value(host);
    EXPECT_LT(diff, 1e-4 * level * level) << "mse " << diff << " level " << level;
  }
}

// docs/design.md M2: quasi-random image positions give a lower error than pseudo-random ones at
// equal sample counts (the pixel counts no longer fluctuate).
TEST(Sampling, SobolImagePositionsBeatRandomOnesAtEqualSamples) {
  Scene scene = builtin_scene("cornell-box");
  const int w = 64, h = 64;
  RenderSettings ref;
  ref.samples = static_cast<uint64_t>(w) * h * 512;
  ref.seed = 1000;
  ref.max_depth = 4;
  auto reference = render_scene(scene, w, h, ref);
  int wins = 0;
  for (uint32_t seed : {1u, 2u, 3u}) {
    RenderSettings s = ref;
    s.samples = static_cast<uint64_t>(w) * h * 8;
    s.seed = seed;
    auto sobol = render_scene(scene, w, h, s);
    s.random_image = true;
    auto random = render_scene(scene, w, h, s);
    double es = mse(*sobol.film, *reference.film), er = mse(*random.film, *reference.film);
    wins += es < er;
    RecordProperty("mse_ratio_random_over_sobol_seed" + std::to_string(seed), std::to_string(er / es));
    EXPECT_LT(es, 0.9 * er) << "seed " << seed << ": sobol " << es << " random " << er;
  }
  EXPECT_EQ(wins, 3);
}
