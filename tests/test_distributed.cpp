// Splitting one render (issue 13, docs/distributed.md): index ranges and parts, the shared
// queue, several devices into one film, and films written, read back and merged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <thread>
#include <vector>

#include "device/native_backend.h"
#include "failing_backend.h"
#include "film/film_file.h"
#include "film/output.h"
#include "render/index_source.h"
#include "render/multi_device.h"
#include "scene/builtin.h"
#include "util/index_range.h"
#include "test_util.h"

namespace rf {
namespace {

TEST(Split, PartsAreDisjointCoverTheRangeAndDifferByOneAtMost) {
  for (uint64_t total : {uint64_t{1}, uint64_t{7}, uint64_t{1000}, uint64_t{1} << 40, UINT64_MAX})
    for (uint64_t n : {uint64_t{1}, uint64_t{2}, uint64_t{3}, uint64_t{7}}) {
      uint64_t at = 0, lo = UINT64_MAX, hi = 0;
      for (uint64_t k = 1; k <= n; ++k) {
        const IndexRange r = part_range(total, k, n);
        EXPECT_EQ(r.begin, at) << total << " " << k << "/" << n;
        at = r.end;
        lo = std::min(lo, r.size()), hi = std::max(hi, r.size());
      }
      EXPECT_EQ(at, total);
      EXPECT_LE(hi - lo, 1u);
    }
  EXPECT_THROW(part_range(10, 0, 3), std::invalid_argument);
  EXPECT_THROW(part_range(10, 4, 3), std::invalid_argument);
  uint64_t k, n;
  parse_part("2/8", &k, &n);
  EXPECT_EQ(k, 2u);
  EXPECT_EQ(n, 8u);
  for (const char* bad : {"", "3", "0/3", "4/3", "1/0", "-1/3", "1/3x", "a/b", "1/99999999999999999999"})
    EXPECT_THROW(parse_part(bad, &k, &n), std::invalid_argument) << bad;
}

TEST(Split, RangesFormatParseJoinAndOverlap) {
  const std::vector<IndexRange> r = {{0, 10}, {20, 30}};
  EXPECT_EQ(format_ranges(r), "0-10,20-30");
  EXPECT_TRUE(parse_ranges("0-10,20-30") == r);
  for (const char* bad : {"", "5", "10-5", "5-5", "0-10,5-20", "20-30,0-10", "0-10,", "x-y"})
    EXPECT_THROW(parse_ranges(bad), std::invalid_argument) << bad;
  EXPECT_TRUE(normalize_ranges({{20, 30}, {0, 10}, {10, 20}, {40, 40}}) == std::vector<IndexRange>({{0, 30}}));
  EXPECT_EQ(ranges_size(r), 20u);
  IndexRange at;
  EXPECT_FALSE(ranges_overlap(r, {{10, 20}, {30, 40}}));
  EXPECT_TRUE(ranges_overlap(r, {{25, 50}}, &at));
  EXPECT_EQ(at.begin, 25u);
  EXPECT_EQ(at.end, 30u);
}

// Four threads take pieces of one queue: every index exactly once.
TEST(Split, QueueHandsEveryIndexOutOnce) {
  RangeQueue q(1000, 1000 + 100000);
  std::vector<std::vector<IndexRange>> got(4);
  std::vector<std::thread> t;
  for (int i = 0; i < 4; ++i)
    t.emplace_back([&, i] {
      IndexRange r;
      while (q.next(static_cast<uint32_t>(1 + 37 * i), &r)) got[static_cast<size_t>(i)].push_back(r);
    });
  for (std::thread& x : t) x.join();
  std::vector<IndexRange> all;
  for (const auto& g : got) all.insert(all.end(), g.begin(), g.end());
  std::sort(all.begin(), all.end(), [](const IndexRange& a, const IndexRange& b) { return a.begin < b.begin; });
  uint64_t at = 1000;
  for (const IndexRange& r : all) {
    ASSERT_EQ(r.begin, at);
    at = r.end;
  }
  EXPECT_EQ(at, 101000u);
  q.close();
  IndexRange r;
  EXPECT_FALSE(q.next(5, &r));
}

// The default add_rows (records, for films out of core) equals the in-memory one.
TEST(Split, AddRowsAsRecordsEqualsDirect) {
  const int w = 37, h = 11;
  std::vector<float4> rows(static_cast<size_t>(w) * 5);
  for (size_t i = 0; i < rows.size(); ++i)
    rows[i] = make_float4(i % 3 ? 0.25f * static_cast<float>(i) : 0.0f, 1.0f, 0.5f, 99.0f);
  MemoryFilm direct(w, h, false), via(w, h, false);
  direct.add_rows(3, 8, rows.data());
  via.Film::add_rows(3, 8, rows.data());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      EXPECT_EQ(direct.sum(x, y).x, via.sum(x, y).x);
      EXPECT_EQ(direct.sum(x, y).z, via.sum(x, y).z);
    }
  EXPECT_EQ(direct.sum(0, 3).y, 1.0f);
  EXPECT_EQ(direct.sum(0, 2).y, 0.0f);
}

struct Box {
  Scene scene = builtin_scene("cornell-box");
  CompiledScene cs = compile_scene(scene, false);
  RfCamera cam = make_camera(scene.camera, 48, 32, scene.filter);
};

RenderSettings settings(const char* integrator) {
  RenderSettings s;
  s.integrator = &integrator_named(integrator);
  s.samples = 48 * 32 * 24;
  s.batch = 4096;  // several batches each
  s.quiet = true;
  return s;
}

// Pixel by pixel within `rel` of each other, zero in the same places.
void expect_close(const MemoryFilm& a, const MemoryFilm& b, double rel, const std::string& what) {
  int bad = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const float3 p = a.value(x, y), q = b.value(x, y);
      for (int c = 0; c < 3; ++c) {
        const double u = c == 0 ? p.x : c == 1 ? p.y : p.z, v = c == 0 ? q.x : c == 1 ? q.y : q.z;
        if ((u == 0) != (v == 0) || std::fabs(u - v) > rel * std::fabs(u)) ++bad;
      }
    }
  EXPECT_EQ(bad, 0) << what;
}

// Two native devices of one thread each share the queue: the image of one device, up to the
// order of additions (every pixel within 1e-5, the bound split_test.sh states), the path
// counts the same, the shares adding up.
TEST(Split, TwoDevicesGiveTheImageOfOne) {
  Box b;
  for (const char* in : {"pt", "lt", "ibpt"}) {
    const RenderSettings s = settings(in);
    MemoryFilm one(48, 32, false), two(48, 32, false);
    {
      auto dev = open_backend(describe_native_device(1), 1);
      render_devices({{dev.get(), &b.cs}}, b.cam, s, one);
    }
    auto d1 = open_backend(describe_native_device(1), 1), d2 = open_backend(describe_native_device(1), 1);
    const RenderStats st = render_devices({{d1.get(), &b.cs}, {d2.get(), &b.cs}}, b.cam, s, two);
    EXPECT_EQ(two.paths(Estimator::Camera), one.paths(Estimator::Camera)) << in;
    EXPECT_EQ(two.paths(Estimator::Light), one.paths(Estimator::Light)) << in;
    ASSERT_EQ(st.shares.size(), 2u);
    EXPECT_EQ(st.shares[0].samples + st.shares[1].samples, s.samples);
    EXPECT_EQ(st.samples, s.samples);
    EXPECT_FALSE(st.stopped);
    expect_close(one, two, 1e-5, in);
  }
}

// A device that fails mid-render stops the other: the error names it and the batch.
TEST(Split, AFailingDeviceStopsTheRender) {
  Box b;
  const RenderSettings s = settings("pt");
  FailingBackend failing(3, 1);
  auto other = open_backend(describe_native_device(1), 1);
  MemoryFilm film(48, 32, false);
  try {
    render_devices({{other.get(), &b.cs}, {&failing, &b.cs}}, b.cam, s, film);
    ADD_FAILURE() << "the failing device did not fail";
  } catch (const DeviceError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find(failing.desc().name + " failed in batch 3"), 0u) << m;
    EXPECT_NE(m.find("CL_OUT_OF_RESOURCES"), std::string::npos) << m;
  }
  RenderSettings chains = settings("pssmlt");
  EXPECT_THROW(render_devices({{other.get(), &b.cs}, {other.get(), &b.cs}}, b.cam, chains, film),
               std::invalid_argument);
}

// A part written as EXR and read back: its provenance, and its sums within float rounding.
TEST(Split, FilmFilesRoundTripAndMerge) {
  Box b;
  RenderSettings s = settings("ibpt");
  MemoryFilm whole(48, 32, false);
  auto dev = open_backend(describe_native_device(), 0);
  render(*dev, b.cs, b.cam, s, whole);
  std::vector<std::string> paths;
  std::vector<FilmFile> files;
  for (uint64_t k = 1; k <= 2; ++k) {
    const IndexRange r = part_range(s.samples, k, 2);
    RenderSettings p = s;
    p.first_index = r.begin;
    p.samples = r.size();
    MemoryFilm film(48, 32, false);
    render(*dev, b.cs, b.cam, p, film);
    FilmProvenance prov;
    prov.identity = {{"scene", "h"},   {"integrator", "ibpt"}, {"width", "48"},
                     {"height", "32"}, {"max_depth", "4"},     {"seed", "0"}};
    prov.paths[0] = film.paths(Estimator::Camera);
    prov.paths[1] = film.paths(Estimator::Light);
    prov.ranges = {r};
    OutputOptions opt;
    put_provenance(prov, opt.metadata);
    paths.push_back(::testing::TempDir() + "/rf_split_part" + std::to_string(k) + ".exr");
    write_image(film, paths.back(), opt);
    files.push_back(read_film_file(paths.back(), merge_paths_per_sample));
    EXPECT_EQ(files.back().provenance.paths[0], prov.paths[0]);
    EXPECT_TRUE(files.back().provenance.ranges == prov.ranges);
    EXPECT_EQ(files.back().provenance.identity.size(), 6u);
  }
  EXPECT_EQ(merge_conflict(files), "");
  MemoryFilm merged(48, 32, false);
  for (const FilmFile& f : files) add_film_file(f, merged);
  EXPECT_EQ(merged.paths(Estimator::Camera), whole.paths(Estimator::Camera));
  expect_close(whole, merged, 1e-5, "merged");
  std::vector<FilmFile> twice = {files[0], files[0]};
  EXPECT_NE(merge_conflict(twice).find("hold the same samples"), std::string::npos);
  for (auto& [k, v] : files[1].provenance.identity)
    if (k == "seed") v = "7";
  EXPECT_NE(merge_conflict(files).find("seed is 0 in"), std::string::npos);
  for (const std::string& p : paths) std::remove(p.c_str());
}

// A film file whose header's parts disagree is no render's film to merge (a count edited would
// merge at the wrong brightness; films without an identity of their render would add films of
// two scenes): counts against the ranges and the integrator, the identity's keys and size,
// and pixels that no render makes (negative) are refused. The control: the same film, as
// written, is read and added.
TEST(Split, FilmFilesWhosePartsDisagreeAreRefused) {
  MemoryFilm film(8, 4, false);
  std::vector<float4> recs;
  for (uint32_t i = 0; i < 32; ++i) recs.push_back(record_make(make_float3(0.5f, 0.25f, 1.0f), i % 8, i / 8));
  film.contribute(recs.data(), recs.size());
  film.add_paths(Estimator::Camera, 100);
  const std::vector<std::pair<std::string, std::string>> identity = {
      {"scene", "h"}, {"integrator", "pt"}, {"width", "8"}, {"height", "4"}, {"max_depth", "4"}, {"seed", "0"}};
  const std::string path = ::testing::TempDir() + "/rf_split_edited.exr";
  auto write = [&](std::vector<std::pair<std::string, std::string>> id, uint64_t camera, uint64_t light,
                   IndexRange range, float pixel) {
    FilmProvenance prov;
    prov.identity = std::move(id);
    prov.paths[0] = camera;
    prov.paths[1] = light;
    prov.ranges = {range};
    OutputOptions opt;
    put_provenance(prov, opt.metadata);
    MemoryFilm f(8, 4, false);
    f.merge(film);
    if (pixel != 0.5f) {
      const float4 one = record_make(make_float3(pixel - 0.5f, 0.0f, 0.0f), 3, 2);
      f.contribute(&one, 1);
    }
    write_image(f, path, opt);
  };
  auto refused = [&](const std::string& why) {
    try {
      FilmFile f = read_film_file(path, merge_paths_per_sample);
      MemoryFilm into(8, 4, false);
      add_film_file(f, into);
      ADD_FAILURE() << why << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  write(identity, 100, 0, {0, 100}, 0.5f);
  {
    FilmFile f = read_film_file(path, merge_paths_per_sample);
    MemoryFilm into(8, 4, false);
    add_film_file(f, into);
    EXPECT_EQ(into.paths(Estimator::Camera), 100u);
  }
  write(identity, 25, 0, {0, 100}, 0.5f);  // four times as bright
  refused("it counts 25 camera and 0 light paths for 100 samples of pt");
  write(identity, 100, 100, {0, 100}, 0.5f);
  refused("it counts 100 camera and 100 light paths");
  write({{"seed", "0"}}, 100, 0, {0, 100}, 0.5f);
  refused("its identity has no scene");
  auto other = identity;
  other[2].second = "16";
  write(other, 100, 0, {0, 100}, 0.5f);
  refused("its identity says 16x4, its pixels are 8x4");
  other = identity;
  other[1].second = "pssmlt";
  write(other, 100, 0, {0, 100}, 0.5f);
  refused("its integrator 'pssmlt' is not one whose films merge");
  write(identity, 100, 0, {0, 100}, -1.0f);
  refused("pixel (3, 2) is not a render's (negative, not finite or beyond 1e30)");
  write(identity, 100, 0, {0, 100}, 1e31f);  // beyond the radiance a scene may give
  refused("pixel (3, 2) is not a render's (negative, not finite or beyond 1e30)");
  const uint64_t many = uint64_t{1} << 63;  // counts whose sums no float holds (fuzz_film_file's finding)
  write(identity, many, 0, {0, many}, 1e29f);
  refused("pixel (3, 2) times its 9223372036854775808 paths overflows a float sum");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace rf
