// The film's contribution paths and stores: every one gives the plain loop's sums, bitwise;
// the out-of-core film keeps to its memory, leaves no file behind, and a film that fits
// nowhere is refused before anything renders.
#include <dirent.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "film/disk_film.h"
#include "film/film.h"
#include "film/placement.h"
#include "film/scatter.h"

namespace {

constexpr int kW = 97, kH = 61;

// Records that pile up on few pixels with colors of very different magnitudes (float sums
// then depend on the order of additions), and every kind of bad record among them.
std::vector<float4> hard_records(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> px(0, kW - 1), py(0, kH - 1), kind(0, 19);
  std::uniform_real_distribution<float> mag(-20.0f, 20.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float4> r(n);
  for (size_t i = 0; i < n; ++i) {
    const int k = kind(rng);
    const uint32_t x = static_cast<uint32_t>(px(rng)), y = static_cast<uint32_t>(py(rng));
    const float3 c = make_float3(std::exp2(mag(rng)), std::exp2(mag(rng)), std::exp2(mag(rng)));
    if (k == 0) r[i] = record_empty();
    else if (k == 1) r[i] = record_make(c, kW + 3, y);                    // outside
    else if (k == 2) r[i] = record_make(make_float3(nan, 1, 1), x, y);     // non-finite
    else if (k == 3) r[i] = record_make(make_float3(0, 0, 0), x, y);       // zero
    else if (k < 10) r[i] = record_make(c, x % 5, y % 3);                  // a crowded corner
    else r[i] = record_make(c, x, y);
  }
  return r;
}

// The rows of a film, as the image writers read them.
std::vector<float> rgb_of(const rf::Film& f) {
  std::vector<float4> rows(static_cast<size_t>(f.width()) * f.height());
  f.read_rows(0, f.height(), rows.data());
  std::vector<float> v;
  for (const float4& p : rows) v.insert(v.end(), {p.x, p.y, p.z});
  return v;
}

bool bitwise_equal(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

void expect_same_stats(const rf::ContributeStats& a, const rf::ContributeStats& b) {
  EXPECT_EQ(a.added, b.added);
  EXPECT_EQ(a.empty, b.empty);
  EXPECT_EQ(a.zero, b.zero);
  EXPECT_EQ(a.rejected_coords, b.rejected_coords);
  EXPECT_EQ(a.rejected_nonfinite, b.rejected_nonfinite);
}

// Feeds the records in chunks of 1000, as the pipeline does, and returns the summed stats.
rf::ContributeStats feed(rf::Film& f, const std::vector<float4>& recs) {
  rf::ContributeStats st;
  for (size_t c = 0; c < recs.size(); c += 1000)
    st.merge(f.contribute(recs.data() + c, std::min<size_t>(1000, recs.size() - c)));
  return st;
}

size_t entries_in(const std::string& dir) {
  size_t n = 0;
  DIR* d = opendir(dir.c_str());
  if (!d) return 0;
  while (dirent* e = readdir(d))
    if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0) ++n;
  closedir(d);
  return n;
}

std::string fresh_dir(const char* name) {
  std::string d = ::testing::TempDir() + "/" + name + "-" + std::to_string(getpid());
  mkdir(d.c_str(), 0700);
  return d;
}

}  // namespace

TEST(FilmStore, EveryContributionPathGivesThePlainLoopsSumsBitwise) {
  const std::vector<float4> recs = hard_records(200000, 11);
  rf::MemoryFilm ref(kW, kH, false, 1);
  const rf::ContributeStats ref_st = scatter_plain(ref.pixel_sums(), recs.data(), recs.size());
  const std::vector<float> want = rgb_of(ref);
  ASSERT_GT(ref_st.added, 100000u);
  ASSERT_GT(ref_st.empty * ref_st.zero * ref_st.rejected_coords * ref_st.rejected_nonfinite, 0u);

  // The test can fail: the same records in another order give other sums.
  {
    std::vector<float4> rev(recs.rbegin(), recs.rend());
    rf::MemoryFilm other(kW, kH, false, 1);
    scatter_plain(other.pixel_sums(), rev.data(), rev.size());
    ASSERT_FALSE(bitwise_equal(rgb_of(other), want)) << "the records do not make the sums order-dependent";
  }
  // scatter_part, every part of several partitions, one after the other
  for (int parts : {1, 2, 3, 5}) {
    rf::MemoryFilm f(kW, kH, false, 1);
    rf::ContributeStats st;
    for (int p = 0; p < parts; ++p) st.merge(scatter_part(f.pixel_sums(), recs.data(), recs.size(), p, parts));
    expect_same_stats(st, ref_st);
    EXPECT_TRUE(bitwise_equal(rgb_of(f), want)) << parts << " parts";
  }
  // the in-memory film on 1, 2 and 3 threads, 4 KB and 2 MB pages
  for (int threads : {1, 2, 3}) {
    rf::MemoryFilm f(kW, kH, threads != 2, threads);
    expect_same_stats(feed(f, recs), ref_st);
    EXPECT_TRUE(bitwise_equal(rgb_of(f), want)) << threads << " threads";
  }
  // out of core: many bands, records on disk; then a disk budget so small that bands fold
  const std::string dir = fresh_dir("rf-disk-film");
  for (uint64_t disk : {uint64_t{1} << 30, uint64_t{64} << 10}) {
    rf::DiskFilm f(kW, kH, dir, 96 * 1024, disk);
    EXPECT_GT(f.layout().bands, 4);
    expect_same_stats(feed(f, recs), ref_st);
    EXPECT_TRUE(bitwise_equal(rgb_of(f), want)) << "disk budget " << disk;
    if (disk < 1024 * 1024) EXPECT_GT(f.folds(), 0);
    else EXPECT_EQ(f.folds(), 0);
    EXPECT_GT(f.peak_disk_bytes(), 0u);
    EXPECT_LE(f.memory_bytes(), 96u * 1024);
    // more records after a read-out: the read-out changed nothing it could not redo
    feed(f, recs);
    rf::MemoryFilm twice(kW, kH, false, 1);
    scatter_plain(twice.pixel_sums(), recs.data(), recs.size());
    scatter_plain(twice.pixel_sums(), recs.data(), recs.size());
    EXPECT_TRUE(bitwise_equal(rgb_of(f), rgb_of(twice)));
  }
  EXPECT_EQ(entries_in(dir), 0u) << "band files left in " << dir;
  rmdir(dir.c_str());
}

TEST(FilmStore, DiskFilmRowsCanBeReadInAnyOrder) {
  const std::vector<float4> recs = hard_records(30000, 5);
  rf::MemoryFilm ref(kW, kH, false, 1);
  scatter_plain(ref.pixel_sums(), recs.data(), recs.size());
  const std::string dir = fresh_dir("rf-disk-film-rows");
  rf::DiskFilm f(kW, kH, dir, 64 * 1024, uint64_t{1} << 30);
  feed(f, recs);
  std::vector<float4> a(static_cast<size_t>(kW) * 7), b(a.size());
  for (int y0 : {50, 3, 27, 54, 0}) {
    f.read_rows(y0, y0 + 7, a.data());
    ref.read_rows(y0, y0 + 7, b.data());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float4)), 0) << "rows from " << y0;
  }
  rmdir(dir.c_str());
}

TEST(FilmStore, PlacementFitsInMemoryGoesOutOfCoreOrRefusesWithTheNumbers) {
  const uint64_t GiB = uint64_t{1} << 30;
  rf::FilmRequest req;
  req.width = req.height = 32768;  // 16 GiB in memory, 12 GiB of sums on disk
  req.disk_dir = "/films";
  rf::DiskSpace disk{100 * GiB, false};
  // fits in 24 GiB less the margin
  EXPECT_FALSE(rf::plan_film(req, 24 * GiB, &disk).out_of_core);
  // does not fit in 8 GiB: out of core, with the disk it may use
  rf::FilmPlan p = rf::plan_film(req, 8 * GiB, &disk);
  EXPECT_TRUE(p.out_of_core);
  EXPECT_LE(p.memory, 8 * GiB);
  EXPECT_GT(p.disk_budget, 90 * GiB);
  // a disk too small for the sums and for the records: refused, saying what it needs and has
  disk.free = 5 * GiB;
  req.max_records = 1ull << 30;  // 16 GiB of records
  try {
    rf::plan_film(req, 8 * GiB, &disk);
    FAIL() << "placed a film that fits nowhere";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("16.0 GiB in memory"), std::string::npos) << m;
    EXPECT_NE(m.find("12.0 GiB on disk"), std::string::npos) << m;
    EXPECT_NE(m.find("5.00 GiB is free"), std::string::npos) << m;
  }
  // few records fit where the sums would not
  req.max_records = 100000000;  // 1.5 GiB of records
  EXPECT_TRUE(rf::plan_film(req, 8 * GiB, &disk).out_of_core);
  // a tmpfs is memory, not disk
  disk = {100 * GiB, true};
  EXPECT_THROW(rf::plan_film(req, 8 * GiB, &disk), std::invalid_argument);
  // --film device must have the dense image in memory
  disk = {100 * GiB, false};
  req.need_dense = true;
  EXPECT_THROW(rf::plan_film(req, 8 * GiB, &disk), std::invalid_argument);
  // --film-memory above what is available
  req.need_dense = false;
  req.memory_limit = 30 * GiB;
  EXPECT_THROW(rf::plan_film(req, 24 * GiB, &disk), std::invalid_argument);
}

TEST(FilmStore, SizesParseInBinaryUnits) {
  EXPECT_EQ(rf::parse_size("4096", "--x"), 4096u);
  EXPECT_EQ(rf::parse_size("512M", "--x"), 512u << 20);
  EXPECT_EQ(rf::parse_size("1.5G", "--x"), 3ull << 29);
  EXPECT_EQ(rf::parse_size("2GiB", "--x"), 2ull << 30);
  EXPECT_EQ(rf::parse_size("1t", "--x"), 1ull << 40);
  for (const char* bad : {"", "G", "-1G", "12Q", "1e9", "0", "1..5G"}) EXPECT_THROW(rf::parse_size(bad, "--x"), std::invalid_argument) << bad;
}
