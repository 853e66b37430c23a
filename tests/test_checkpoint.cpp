// The checkpoint file (render/checkpoint.h): what is written is read back exactly, into either
// film store; a file cut anywhere or with any byte changed is refused, never half-used; the
// scene hash tells scenes apart and does not depend on the device. The resume itself (a render
// killed and resumed equals one uninterrupted) is tests/resume_test.sh's.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "device/native_backend.h"
#include "failing_backend.h"
#include "film/disk_film.h"
#include "render/checkpoint.h"
#include "render/markov.h"
#include "render/render.h"
#include "scene/builtin.h"
#include "shared/rf_record.h"

namespace rf {
namespace {

std::string temp_path(const std::string& name) {
  return (::testing::TempDir().empty() ? std::string("/tmp/") : ::testing::TempDir()) + "rf_ck_" +
         std::to_string(getpid()) + "_" + name;
}

std::vector<unsigned char> read_all(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return std::vector<unsigned char>(std::istreambuf_iterator<char>(f), {});
}
void write_all(const std::string& p, const std::vector<unsigned char>& b, size_t n) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(n));
}

// A film of random sums (a quarter of the pixels left zero) and its path counts.
void fill(Film& film, uint32_t seed, uint64_t camera = 12345, uint64_t light = 678) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 10.0f);
  std::vector<float4> recs;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x)
      if (rng() % 4 != 0)
        for (int k = 0; k < 3; ++k)  // several records a pixel: sums that are not one float's value
          recs.push_back(
              record_make(make_float3(u(rng), u(rng), u(rng)), static_cast<uint32_t>(x), static_cast<uint32_t>(y)));
  film.contribute(recs.data(), recs.size());
  film.add_paths(Estimator::Camera, camera);
  film.add_paths(Estimator::Light, light);
}

std::vector<float4> rows(const Film& f) {
  std::vector<float4> out(static_cast<size_t>(f.width()) * f.height());
  f.read_rows(0, f.height(), out.data());
  return out;
}

Checkpoint chain_checkpoint(int w, int h) {
  Checkpoint ck;
  ck.width = w;
  ck.height = h;
  ck.samples = 1000;
  ck.identity = {{"scene", "0123456789abcdef"}, {"integrator", "mmlt"}, {"large_step", "0x1.3333333333333p-2"}};
  ck.args = {"--scene", "cornell-box", "-D", "name=a value with spaces, 100% and\na newline", "--quiet"};
  ResumeState& r = ck.state;
  r.chains = 4;
  r.steps = 250;
  r.done = 1000;
  r.steps_per_pass = 50;
  r.stats.bootstrap = 512;
  r.stats.b = 0.123456789012345;
  r.stats.b_stderr = 0.001;
  r.stats.bootstrap_seconds = 1.5;
  r.params.b = 0.5f;
  r.params.scale[3] = 2.25f;
  r.params.large_density[3] = 0.75f;
  const uint32_t dims = 7, recs = 2;
  for (uint32_t i = 0; i < r.chains * dims; ++i) r.chain_state.samples.push_back(static_cast<float>(i) / 29.0f);
  for (uint32_t i = 0; i < r.chains * recs; ++i)
    r.chain_state.records.push_back(record_make(make_float3(0.1f * i, 0.2f, 0.3f), i, 1));
  r.chain_state.values = {1.0f, 2.0f, 0.0f, 4.5f};
  r.chain_state.depths = {1, 2, 3, 4};
  for (uint32_t c = 0; c < r.chains; ++c)  // proposed, accepted (large steps), then small steps
    for (uint32_t k : {100 + c, 60 + c, 900 + c, 300 + c}) r.chain_state.counters.push_back(k);
  r.params.chains = r.chains;
  r.params.dims = dims;
  r.params.records = recs;
  return ck;
}

TEST(Checkpoint, WhatIsWrittenIsReadBackExactly) {
  const int w = 37, h = 23;
  MemoryFilm film(w, h, false);
  fill(film, 1, 1000, 0);  // a Markov-chain film counts its mutations as camera paths
  Checkpoint ck = chain_checkpoint(w, h);
  ck.paths[0] = film.paths(Estimator::Camera);
  ck.paths[1] = film.paths(Estimator::Light);
  const std::string p = temp_path("roundtrip");
  write_checkpoint(p, ck, film);

  MemoryFilm back(w, h, false);
  const Checkpoint r = read_checkpoint(p, &back);
  std::remove(p.c_str());
  const std::vector<float4> a = rows(film), b = rows(back);
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::memcmp(&a[i], &b[i], 3 * sizeof(float)), 0) << "pixel " << i;
  }
  EXPECT_EQ(back.paths(Estimator::Camera), 1000u);
  EXPECT_EQ(back.paths(Estimator::Light), 0u);
  EXPECT_EQ(r.identity, ck.identity);
  EXPECT_EQ(r.args, ck.args);
  EXPECT_EQ(r.samples, ck.samples);
  EXPECT_EQ(r.state.done, 1000u);
  EXPECT_EQ(r.state.steps, 250u);
  EXPECT_EQ(r.state.steps_per_pass, 50u);
  EXPECT_EQ(r.state.stats.bootstrap, 512u);
  EXPECT_EQ(r.state.stats.b, ck.state.stats.b);  // hex floats: exact
  EXPECT_EQ(r.state.stats.bootstrap_seconds, 1.5);
  EXPECT_EQ(std::memcmp(&r.state.params, &ck.state.params, sizeof(RfChainParams)), 0);
  EXPECT_EQ(r.state.chain_state.samples, ck.state.chain_state.samples);
  EXPECT_EQ(r.state.chain_state.values, ck.state.chain_state.values);
  EXPECT_EQ(r.state.chain_state.depths, ck.state.chain_state.depths);
  EXPECT_EQ(r.state.chain_state.counters, ck.state.chain_state.counters);
  ASSERT_EQ(r.state.chain_state.records.size(), ck.state.chain_state.records.size());
  EXPECT_EQ(std::memcmp(r.state.chain_state.records.data(), ck.state.chain_state.records.data(),
                        ck.state.chain_state.records.size() * sizeof(float4)),
            0);
}

// An out-of-core film restored from a checkpoint reads back the same sums, and records added
// after it sum as they would have in the uninterrupted film.
TEST(Checkpoint, RestoresIntoAnOutOfCoreFilm) {
  const int w = 64, h = 48;
  MemoryFilm film(w, h, false);
  fill(film, 2, 10, 10);
  Checkpoint ck;
  ck.width = w;
  ck.height = h;
  ck.samples = 10;
  ck.identity = {{"integrator", "ibpt"}};
  ck.state.done = 10;
  ck.state.batch = 10;
  ck.paths[0] = ck.paths[1] = 10;
  const std::string p = temp_path("disk");
  write_checkpoint(p, ck, film);
  DiskFilm disk(w, h, "/tmp", 64 << 10, uint64_t{1} << 30);  // 64 KiB of memory: several bands
  ASSERT_GT(disk.layout().bands, 2);
  read_checkpoint(p, &disk);
  std::remove(p.c_str());
  MemoryFilm more(w, h, false);
  fill(more, 3);
  std::vector<float4> recs;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float4 s = more.sum(x, y);
      recs.push_back(record_make(make_float3(s.x, s.y, s.z), x, y));
    }
  disk.contribute(recs.data(), recs.size());
  film.contribute(recs.data(), recs.size());
  const std::vector<float4> a = rows(film), b = rows(disk);
  for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(std::memcmp(&a[i], &b[i], 3 * sizeof(float)), 0) << "pixel " << i;
}

// Every cut of the file and a changed byte anywhere (the header, the film, the chains, the
// trailer) is refused with std::invalid_argument before anything is used.
TEST(Checkpoint, TruncatedOrChangedFilesAreRefused) {
  const int w = 9, h = 5;
  MemoryFilm film(w, h, false);
  fill(film, 4, 1000, 0);
  const std::string p = temp_path("damage"), q = temp_path("damaged");
  Checkpoint ck = chain_checkpoint(w, h);
  ck.paths[0] = 1000;
  write_checkpoint(p, ck, film);
  const std::vector<unsigned char> good = read_all(p);
  ASSERT_GT(good.size(), 600u);
  {
    MemoryFilm f(w, h, false);
    EXPECT_NO_THROW(read_checkpoint(p, &f));
  }
  for (size_t n = 0; n < good.size(); n += (n < 64 ? 1 : 7)) {
    write_all(q, good, n);
    MemoryFilm f(w, h, false);
    EXPECT_THROW(read_checkpoint(q, &f), std::invalid_argument) << "cut to " << n << " bytes";
  }
  for (size_t at = 0; at < good.size(); at += 3) {
    std::vector<unsigned char> bad = good;
    bad[at] ^= 0x10;
    write_all(q, bad, bad.size());
    MemoryFilm f(w, h, false);
    try {
      read_checkpoint(q, &f);
      ADD_FAILURE() << "byte " << at << " changed: accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("checkpoint " + q + ": "), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "byte " << at << ": " << e.what();
    }
  }
  std::vector<unsigned char> longer = good;
  longer.push_back(0);
  write_all(q, longer, longer.size());
  MemoryFilm f(w, h, false);
  EXPECT_THROW(read_checkpoint(q, &f), std::invalid_argument);
  std::remove(p.c_str());
  std::remove(q.c_str());
}

// The checkpoint's layout (checkpoint.cpp), taken apart and put together again with its header
// edited and its size, trailer and checksum recomputed: what an edit that the checksum cannot
// see looks like.
struct Parts {
  std::string header;
  std::vector<unsigned char> body;  // the film and the chains, as stored
};
Parts take_apart(const std::vector<unsigned char>& f) {
  uint64_t h = 0;
  std::memcpy(&h, f.data() + 8, 8);
  Parts p;
  p.header.assign(reinterpret_cast<const char*>(f.data()) + 16, h);
  p.body.assign(f.begin() + 16 + static_cast<std::ptrdiff_t>(h), f.end() - 16);
  return p;
}
std::vector<unsigned char> put_together(const Parts& p) {
  std::vector<unsigned char> f(8);
  std::memcpy(f.data(), "RFCHKPT\n", 8);
  const uint64_t h = p.header.size();
  f.insert(f.end(), reinterpret_cast<const unsigned char*>(&h), reinterpret_cast<const unsigned char*>(&h) + 8);
  f.insert(f.end(), p.header.begin(), p.header.end());
  f.insert(f.end(), p.body.begin(), p.body.end());
  const uint64_t end = f.size();
  const uint32_t crc = static_cast<uint32_t>(crc32_z(crc32_z(0L, Z_NULL, 0), f.data() + 8, end - 8));
  f.insert(f.end(), reinterpret_cast<const unsigned char*>(&end), reinterpret_cast<const unsigned char*>(&end) + 8);
  f.insert(f.end(), reinterpret_cast<const unsigned char*>(&crc), reinterpret_cast<const unsigned char*>(&crc) + 4);
  f.insert(f.end(), {'E', 'N', 'D', '\n'});
  return f;
}
std::string replace_line(std::string header, const std::string& key, const std::string& value) {
  const size_t at = header.find("\n" + key + " ");
  const size_t end = header.find('\n', at + 1);
  return header.replace(at + 1, end - at - 1, key + " " + value);
}

// What a checksum cannot catch, an edit with the checksum recomputed, is checked where the
// checkpoint's parts must agree: path counts with the samples done and the integrator (a count
// edited resumed at the wrong brightness), the pixels' sums (never negative), the chains'
// state (primary samples in [0, 1], contributions and records finite, lengths and counters).
TEST(Checkpoint, EditsWithTheChecksumRecomputedAreRefusedWhereThePartsDisagree) {
  const int w = 6, h = 4;
  const std::string p = temp_path("edit"), q = temp_path("edited");
  auto refused = [&](const std::vector<unsigned char>& bytes, const std::string& why) {
    write_all(q, bytes, bytes.size());
    MemoryFilm f(w, h, false);
    try {
      read_checkpoint(q, &f);
      ADD_FAILURE() << why << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  // an index render: ibpt, 24 samples done of 100, both estimators counting them
  MemoryFilm film(w, h, false);
  fill(film, 5, 24, 24);
  Checkpoint ck;
  ck.width = w, ck.height = h, ck.samples = 100;
  ck.identity = {{"scene", "0123456789abcdef"}, {"integrator", "ibpt"}};
  ck.state.done = 24, ck.state.batch = 8;
  ck.paths[0] = ck.paths[1] = 24;
  write_checkpoint(p, ck, film);
  const Parts good = take_apart(read_all(p));
  {  // the control: taken apart and put together unchanged, it is read
    write_all(q, put_together(good), put_together(good).size());
    MemoryFilm f(w, h, false);
    EXPECT_NO_THROW(read_checkpoint(q, &f));
  }
  Parts e = good;
  e.header = replace_line(good.header, "paths_camera", "6");  // four times as bright
  refused(put_together(e), "its film counts 6 camera and 24 light paths for 24 samples of ibpt");
  e.header = replace_line(good.header, "paths_light", "0");
  refused(put_together(e), "its film counts 24 camera and 0 light paths");
  e.header = replace_line(good.header, "done", "101");
  refused(put_together(e), "101 samples done of 100");
  e.header = replace_line(good.header, "id.integrator", "magic");
  refused(put_together(e), "its integrator 'magic' is none of rayfilm's");
  e.header = replace_line(good.header, "batch", "0");
  refused(put_together(e), "a batch of 0 samples");
  e = good;
  const float minus = -1.0f;
  std::memcpy(e.body.data() + 12 * 5, &minus, 4);  // pixel 5's red sum
  refused(put_together(e), "a pixel's sums are negative");
  // a Markov-chain render: its state's values
  MemoryFilm chain_film(w, h, false);
  fill(chain_film, 6, 1000, 0);
  Checkpoint cc = chain_checkpoint(w, h);
  cc.paths[0] = 1000;
  write_checkpoint(p, cc, chain_film);
  const Parts chain = take_apart(read_all(p));
  {
    write_all(q, put_together(chain), put_together(chain).size());
    MemoryFilm f(w, h, false);
    EXPECT_NO_THROW(read_checkpoint(q, &f));
  }
  const size_t state = static_cast<size_t>(w) * h * 12 + sizeof(RfChainParams);  // the primary samples
  e = chain;
  const float past = 1.5f;
  std::memcpy(e.body.data() + state + 4 * 3, &past, 4);
  refused(put_together(e), "a chain's primary sample is outside [0, 1]");
  e = chain;
  const float inf = INFINITY;
  std::memcpy(e.body.data() + state + 4 * 28 + 16 * 2, &inf, 4);  // a record's red
  refused(put_together(e), "a chain's record is negative or not finite");
  e = chain;
  e.header = replace_line(chain.header, "paths_light", "5");
  refused(put_together(e), "its film counts 1000 camera and 5 light paths");
  std::remove(p.c_str());
  std::remove(q.c_str());
}

TEST(Checkpoint, AFailedWriteKeepsTheLastCheckpoint) {
  const int w = 16, h = 16;
  MemoryFilm film(w, h, false);
  fill(film, 5);
  Checkpoint ck;
  ck.width = w;
  ck.height = h;
  ck.samples = 1;
  const std::string p = temp_path("keep");
  write_checkpoint(p, ck, film);
  const std::vector<unsigned char> before = read_all(p);
  MemoryFilm other(w + 1, h, false);
  EXPECT_THROW(write_checkpoint(p, ck, other), std::logic_error);  // a film of another size
  EXPECT_THROW(write_checkpoint("/proc/rayfilm-checkpoint", ck, film), std::runtime_error);
  EXPECT_EQ(read_all(p), before);
  std::remove(p.c_str());
}

TEST(Checkpoint, SceneHashTellsScenesApart) {
  const Scene box = builtin_scene("cornell-box");
  const RfCamera cam = make_camera(box.camera, 64, 64, box.filter);
  const std::string h = scene_hash(compile_scene(box, false), cam);
  EXPECT_EQ(h.size(), 16u);
  EXPECT_EQ(scene_hash(compile_scene(builtin_scene("cornell-box"), false), cam), h);
  Scene changed = builtin_scene("cornell-box");
  ASSERT_FALSE(changed.materials.empty());
  changed.materials[0].albedo.x *= 0.5f;
  EXPECT_NE(scene_hash(compile_scene(changed, false), cam), h);
  EXPECT_NE(scene_hash(compile_scene(box, false), make_camera(box.camera, 64, 65, box.filter)), h);
  EXPECT_NE(scene_hash(compile_scene(builtin_scene("cornell-teapot"), false), cam), h);
}

TEST(Checkpoint, IdentitiesAreComparedByName) {
  const std::vector<std::pair<std::string, std::string>> a = {{"scene", "x"}, {"max_depth", "6"}};
  EXPECT_EQ(compare_identity(a, a), "");
  EXPECT_EQ(compare_identity(a, {{"scene", "x"}, {"max_depth", "3"}}),
            "max_depth: the checkpoint has 6, this render 3");
  EXPECT_NE(compare_identity(a, {{"scene", "x"}}), "");
  EXPECT_NE(compare_identity(a, {{"scene", "x"}, {"max_depth", "6"}, {"seed", "1"}}), "");
}


// A device that fails mid-render: the error names the device and the step, the checkpoint
// written before it is the last complete one, and a render resumed from it on a working device
// equals the uninterrupted render.
TEST(Checkpoint, ADeviceFaultNamesTheStepAndLeavesTheLastCheckpoint) {
  const Scene scene = builtin_scene("cornell-box");
  const CompiledScene cs = compile_scene(scene, false);
  const int w = 32, h = 32;
  const RfCamera cam = make_camera(scene.camera, w, h, scene.filter);
  for (const char* in : {"ibpt", "pssmlt"}) {
    SCOPED_TRACE(in);
    const bool chains = std::string(in) == "pssmlt";
    RenderSettings s;
    s.integrator = &integrator_named(in);
    s.samples = chains ? 10 * kPassMutations : 20 * 1024;  // 10 passes or 20 batches
    s.batch = chains ? 0 : 1024;
    s.chains = chains ? 64 : 0;
    s.max_depth = 4;
    s.quiet = true;
    MemoryFilm whole(w, h, false);
    {
      FailingBackend ok(-1);
      render(ok, cs, cam, s, whole);
    }
    const std::string p = temp_path(std::string("fault_") + in);
    MemoryFilm film(w, h, false);
    uint64_t saved = 0;
    s.checkpoint_due = [] { return true; };  // one before every batch but the first
    s.checkpoint = [&](const ResumeState& r) {
      Checkpoint ck;
      ck.width = w;
      ck.height = h;
      ck.samples = s.samples;
      ck.identity = {{"integrator", s.integrator->name()}};
      ck.paths[0] = film.paths(Estimator::Camera);
      ck.paths[1] = film.paths(Estimator::Light);
      ck.state = r;
      write_checkpoint(p, ck, film);
      saved = r.done;
    };
    FailingBackend failing(6);
    try {
      render(failing, cs, cam, s, film);
      ADD_FAILURE() << "the failing device did not fail";
    } catch (const DeviceError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.find(failing.desc().name + " failed in "), 0u) << m;
      EXPECT_NE(m.find(chains ? "pass 6 (steps " : "batch 6 (samples 5120 to 6143)"), std::string::npos) << m;
      EXPECT_NE(m.find("CL_OUT_OF_RESOURCES"), std::string::npos) << m;
    }
    EXPECT_GT(saved, 0u);
    MemoryFilm resumed(w, h, false);
    Checkpoint ck = read_checkpoint(p, &resumed);
    std::remove(p.c_str());
    EXPECT_EQ(ck.state.done, saved);
    RenderSettings r = s;
    r.checkpoint = nullptr;
    r.checkpoint_due = nullptr;
    r.resume = &ck.state;
    FailingBackend ok(-1);
    render(ok, cs, cam, r, resumed);
    int differ = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) differ += std::memcmp(&whole.sum(x, y), &resumed.sum(x, y), 3 * sizeof(float)) != 0;
    EXPECT_EQ(differ, 0);
    EXPECT_EQ(resumed.paths(Estimator::Camera), whole.paths(Estimator::Camera));
    EXPECT_EQ(resumed.paths(Estimator::Light), whole.paths(Estimator::Light));
  }
}

}  // namespace
}  // namespace rf
