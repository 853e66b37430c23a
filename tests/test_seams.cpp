// test_seams.cpp: the seams between the render and its devices. A render's state is its own
// (two renders at once, different seeds, each equal to itself alone); a pass is added to one
// backend without touching the others; the device film comes back through the generic end().
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "device/native_passes.h"
#include "shared/rf_record.h"
#include "test_util.h"

namespace rf {
namespace {

std::vector<float4> sums_of(const MemoryFilm& f) {
  std::vector<float4> v(static_cast<size_t>(f.width()) * f.height());
  f.read_rows(0, f.height(), v.data());
  return v;
}
bool same_bits(const std::vector<float4>& a, const std::vector<float4>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float4)) == 0;
}

struct Job {
  const Integrator* integrator;
  uint32_t seed;
};

// A render on a native device of its own (one worker thread), with or without another at once:
// several batches (or passes of chain steps), so that two renders interleave.
std::vector<float4> render_on(Backend& dev, const CompiledScene& cs, const RfCamera& cam, const Job& j) {
  RenderSettings s;
  s.integrator = j.integrator;
  s.seed = j.seed;
  s.samples = static_cast<uint64_t>(cam.width) * cam.height * 8;
  if (j.integrator->chains())
    s.chains = 64;
  else
    s.batch = 2048;
  s.quiet = true;
  MemoryFilm film(cam.width, cam.height);
  render(dev, cs, cam, s, film);
  return sums_of(film);
}

// Two renders at once on two native devices, with different seeds (the native device prepares
// each render's Sobol scramble seeds): each image equals, bit for bit, the same render alone.
// The control: the two seeds' images differ, so equality is not that of any two renders.
TEST(Seams, ConcurrentRendersWithDifferentSeedsEachEqualTheirRenderAlone) {
  const Scene scene = builtin_scene("cornell-box");
  const CompiledScene cs = compile_scene(scene, false);
  const RfCamera cam = make_camera(scene.camera, 40, 30, scene.filter);
  for (const char* name : {"pt", "lt", "ibpt", "pssmlt"}) {
    SCOPED_TRACE(name);
    const Job a{&integrator_named(name), 11u}, b{&integrator_named(name), 9001u};
    auto dev_a = open_backend(describe_native_device(1), 1), dev_b = open_backend(describe_native_device(1), 1);
    const std::vector<float4> alone_a = render_on(*dev_a, cs, cam, a), alone_b = render_on(*dev_b, cs, cam, b);
    std::vector<float4> both_a, both_b;
    std::thread ta([&] { both_a = render_on(*dev_a, cs, cam, a); });
    std::thread tb([&] { both_b = render_on(*dev_b, cs, cam, b); });
    ta.join();
    tb.join();
    EXPECT_TRUE(same_bits(both_a, alone_a));
    EXPECT_TRUE(same_bits(both_b, alone_b));
    EXPECT_FALSE(same_bits(alone_a, alone_b));
  }
}

// A pass that exists on the native device alone, registered by this test: item j writes the
// record (j, 0, 0) at pixel (j % width, j / width % height) and counts itself in its state.
bool fill_records(const NativePassArgs& a, uint32_t b, uint32_t e, int) {
  uint32_t* counts = a.buffer<uint32_t>(0);
  for (uint32_t j = b; j < e; ++j) {
    const uint x = j % static_cast<uint>(a.camera->width), y = j / a.camera->width % a.camera->height;
    a.records[j] = record_make(make_float3(static_cast<float>(j), 0.0f, 0.0f), x, y);
    counts[j] = j + 1;
  }
  return false;
}

PassSetup fill_setup(uint32_t n, FilmMode film) {
  PassSetup setup;
  setup.batch = n;
  setup.slots = 1;
  setup.film = film;
  setup.state = {{"counts", n * sizeof(uint32_t)}};
  setup.passes = {{"test_fill_records", "test fill", {"counts"}}};
  return setup;
}

Launch fill_launch(uint32_t n) {
  Launch l;
  l.pass = 0;
  l.items = l.records = n;
  l.slot = 0;
  return l;
}

// The new pass runs on the native device through the generic launch and state calls, its
// records reach the host, and its device film comes back from end() holding the records' sums.
// The OpenCL backend, untouched, refuses the pass it does not have before running anything.
TEST(Seams, APassAddedToOneBackendRunsThereAndTheOthersRefuseIt) {
  register_native_pass("test_fill_records", fill_records);
  const Scene scene = builtin_scene("cornell-box");
  const CompiledScene cs = compile_scene(scene, false);
  const RfCamera cam = make_camera(scene.camera, 16, 8, scene.filter);
  const uint32_t n = 300;  // more items than pixels: pixels get several records
  auto dev = open_backend(describe_native_device(2), 2);

  dev->begin(cs, cam, fill_setup(n, FilmMode::Host));
  dev->launch(fill_launch(n));
  const float4* recs = dev->wait_records(0, n);
  ASSERT_NE(recs, nullptr);
  for (uint32_t j = 0; j < n; ++j) {
    ASSERT_EQ(recs[j].x, static_cast<float>(j));
    ASSERT_EQ(record_pixel_x(record_bits(recs[j])), j % 16u);
  }
  dev->release(0);
  std::vector<uint32_t> counts(n);
  dev->read_state("counts", counts.data(), n * sizeof(uint32_t));
  for (uint32_t j = 0; j < n; ++j) ASSERT_EQ(counts[j], j + 1);
  EXPECT_TRUE(dev->end().empty());  // no device film: no image

  dev->begin(cs, cam, fill_setup(n, FilmMode::Device));
  dev->launch(fill_launch(n));
  EXPECT_EQ(dev->wait_records(0, n), nullptr);  // consumed on the device
  dev->release(0);
  const std::vector<float> image = dev->end();
  ASSERT_EQ(image.size(), 16u * 8u * 4u);
  for (uint32_t p = 0; p < 16u * 8u; ++p) {
    double want = 0;
    for (uint32_t j = p; j < n; j += 16u * 8u) want += j;
    EXPECT_EQ(image[4 * p], static_cast<float>(want)) << "pixel " << p;
  }

  Backend& cl = test::backend(test::On::OpenCL);
  EXPECT_ANY_THROW(cl.begin(cs, cam, fill_setup(n, FilmMode::Host)));
  // and a pass the native device lacks is refused by name
  PassSetup missing = fill_setup(n, FilmMode::Host);
  missing.passes[0].kernel = "no_such_pass";
  try {
    dev->begin(cs, cam, missing);
    ADD_FAILURE() << "begin accepted a pass the native device does not have";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_pass"), std::string::npos) << e.what();
  }
}

// Path tracing with the device film, on both backends through the same driver: the image the
// device hands back from end() holds, to float rounding of the additions' order, the sums the
// host film gets from the same records.
TEST(Seams, TheDeviceFilmComesBackThroughEndOnEveryBackend) {
  const Scene scene = builtin_scene("cornell-box");
  for (test::On on : {test::On::Native, test::On::OpenCL}) {
    SCOPED_TRACE(test::on_name(on));
    RenderSettings s;
    s.integrator = &integrator_named("pt");
    s.samples = 24 * 18 * 4;
    const test::Rendered host = test::render_scene(scene, 24, 18, s, on);
    s.film = FilmMode::Device;
    const test::Rendered device = test::render_scene(scene, 24, 18, s, on);
    EXPECT_EQ(device.film->paths(Estimator::Camera), host.film->paths(Estimator::Camera));
    const std::vector<float4> a = sums_of(*host.film), b = sums_of(*device.film);
    double sa = 0, sb = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_NEAR(b[i].x, a[i].x, 1e-4 * (1 + std::fabs(a[i].x))) << i;
      sa += a[i].x, sb += b[i].x;
    }
    EXPECT_GT(sa, 0.0);
    EXPECT_NEAR(sb, sa, 1e-5 * sa);
  }
}

}  // namespace
}  // namespace rf
