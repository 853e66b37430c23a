#include "app/bench_film.h"

#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "film/film.h"
#include "film/placement.h"
#include "film/scatter.h"
#include "shared/rf_morton.h"
#include "shared/rf_rng.h"
#include "shared/rf_sobol.h"
#include "util/work_queue.h"
#include "util/cpus.h"

namespace rf {
namespace {

// Records per staging slot, as a render hands them to the film (the default batch).
constexpr size_t kChunk = 65536;

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// Camera records: the whole-image Sobol positions of consecutive sample indices, each chunk
// sorted by Morton code of its pixels (what pt writes). Light records: pixels at random
// (where light paths splat).
std::vector<float4> make_records(int w, int h, size_t n, bool camera) {
  std::vector<float4> r(n);
  std::vector<std::pair<uint32_t, uint32_t>> keyed;
  for (size_t c = 0; c < n; c += kChunk) {
    const size_t m = std::min(kChunk, n - c);
    keyed.resize(m);
    for (size_t i = 0; i < m; ++i) {
      uint32_t x, y;
      if (camera) {
        const float2 p = image_position(c + i, 7u, 0, w, h);
        x = image_pixel(p.x, w), y = image_pixel(p.y, h);
      } else {
        const uint32_t a = hash_u32(static_cast<uint32_t>(c + i) * 2u + 1u), b = hash_u32(a ^ 0x9e3779b9u);
        x = static_cast<uint32_t>((static_cast<uint64_t>(a) * static_cast<uint64_t>(w)) >> 32);
        y = static_cast<uint32_t>((static_cast<uint64_t>(b) * static_cast<uint64_t>(h)) >> 32);
      }
      keyed[i] = {camera ? morton_encode(x, y) : static_cast<uint32_t>(i), record_pack_pixel(x, y)};
    }
    if (camera) std::sort(keyed.begin(), keyed.end());
    for (size_t i = 0; i < m; ++i) r[c + i] = make_float4(0.5f, 0.25f, 0.125f, as_float(keyed[i].second));
  }
  return r;
}

// The machine's random read-modify-write rate over `pixels`: every thread adds to random
// pixels of its own stream, prefetched a group ahead, with no record to read or check: what
// a scatter into this memory cannot beat.
double rmw_rate(const PixelSums& img, WorkQueue& q, size_t ops) {
  const size_t n = static_cast<size_t>(img.width) * img.height;
  const int t = q.threads();
  const double t0 = now_seconds();
  q.wait(q.submit(static_cast<uint32_t>(t), 1, [&](uint32_t b, uint32_t e, int) {
    for (uint32_t part = b; part < e; ++part) {
      uint64_t s = 0x9e3779b97f4a7c15ull * (part + 1);
      constexpr int kGroup = 32;  // pipelined as scatter.cpp is: prefetch one group, add the one before
      size_t at[2][kGroup];
      int cur = 0;
      for (size_t i = 0; i < ops / t + kGroup; i += kGroup) {
        for (int j = 0; j < kGroup; ++j) {
          s ^= s << 13, s ^= s >> 7, s ^= s << 17;
          at[cur][j] = static_cast<size_t>((static_cast<unsigned __int128>(s) * n) >> 64);
          __builtin_prefetch(img.pixels + at[cur][j], 1, 3);
        }
        cur ^= 1;
        if (i > 0)
          for (int j = 0; j < kGroup; ++j) img.pixels[at[cur][j]].x += 1.0f;
      }
    }
  }));
  return static_cast<double>(ops) / (now_seconds() - t0);
}

struct Row {
  int w, h;
  std::string order, method;
  double mrps, fraction;
};

bool parse_size_arg(const std::string& s, int* w, int* h) {
  size_t x = s.find('x');
  try {
    *w = std::stoi(s.substr(0, x));
    *h = x == std::string::npos ? *w : std::stoi(s.substr(x + 1));
  } catch (...) {
    return false;
  }
  return *w >= 1 && *h >= 1 && *w <= RF_MAX_IMAGE_DIM && *h <= RF_MAX_IMAGE_DIM;
}

}  // namespace

int bench_film(const FilmBenchOptions& opt) {
  const int threads = opt.threads > 0 ? opt.threads : usable_cpus();
  if (opt.records < kChunk) throw std::invalid_argument("--records must be at least 65536");
  if (opt.repeats < 1 || opt.repeats > 100) throw std::invalid_argument("--repeat must be between 1 and 100");
  std::vector<std::pair<int, int>> sizes;
  for (const std::string& s : opt.sizes) {
    int w, h;
    if (!parse_size_arg(s, &w, &h))
      throw std::invalid_argument("--sizes " + s + ": expected N or WxH, each 1..65535");
    sizes.push_back({w, h});
  }
  WorkQueue queue(threads, "the benchmark's threads");
  std::vector<Row> rows;
  std::vector<std::pair<std::string, double>> rmw;
  if (!opt.json)
    std::printf("rayfilm bench film: %zu records per pass, median of %d passes, %d threads for rayfilm's "
                "contribution\n%-13s %-7s %-36s %10s %9s\n",
                opt.records, opt.repeats, threads, "size", "order", "method", "M rec/s", "of RMW");
  for (auto [w, h] : sizes) {
    const uint64_t film_bytes = memory_film_bytes(w, h);
    const uint64_t need = 2 * film_bytes + 2 * opt.records * sizeof(float4);
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    if (need > host_memory_available() * 9 / 10) {
      if (!opt.json) std::printf("%-13s skipped: needs %s, more than the memory available\n", size.c_str(), format_bytes(need).c_str());
      continue;
    }
    // Two films (2 MB and 4 KB pages), every page touched before any timing; the machine's
    // limit is measured over the first. The methods take turns within each pass, so that the
    // machine's moods (it is shared) fall on all of them alike.
    MemoryFilm huge(w, h, true, threads), small(w, h, false, 1);
    std::memset(huge.pixel_sums().pixels, 0, film_bytes);
    std::memset(small.pixel_sums().pixels, 0, film_bytes);
    const std::vector<float4> recs[2] = {make_records(w, h, opt.records, true), make_records(w, h, opt.records, false)};
    enum Method { Plain4K, Plain2M, Ours1, OursT, kMethods };
    const char* names[kMethods] = {"paper's plain loop, 4 KB pages", "paper's plain loop, 2 MB pages",
                                   "rayfilm, 1 thread, 2 MB pages", "rayfilm, 2 MB pages"};
    const std::string ours_t = "rayfilm, " + std::to_string(threads) + " threads, 2 MB pages";
    names[OursT] = ours_t.c_str();
    const int methods = threads > 1 ? kMethods : OursT;
    std::vector<double> lim, rate[2][kMethods];
    for (int r = 0; r < opt.repeats; ++r) {
      lim.push_back(rmw_rate(huge.pixel_sums(), queue, opt.records));
      for (int o = 0; o < 2; ++o)
        for (int m = 0; m < methods; ++m) {
          const double t0 = now_seconds();
          for (size_t c = 0; c < recs[o].size(); c += kChunk) {
            const size_t k = std::min(kChunk, recs[o].size() - c);
            const float4* chunk = recs[o].data() + c;
            if (m == Plain4K) scatter_plain(small.pixel_sums(), chunk, k);
            else if (m == Plain2M) scatter_plain(huge.pixel_sums(), chunk, k);
            else if (m == Ours1) scatter_part(huge.pixel_sums(), chunk, k, 0, 1);
            else huge.contribute(chunk, k);
          }
          rate[o][m].push_back(static_cast<double>(recs[o].size()) / (now_seconds() - t0));
        }
    }
    const double limit = median(lim);
    rmw.push_back({size, limit});
    if (!opt.json) std::printf("%-13s %-7s %-36s %10.1f %8.0f%%\n", size.c_str(), "random", "machine RMW limit, 2 MB pages",
                               limit * 1e-6, 100.0);
    for (int o = 0; o < 2; ++o)
      for (int m = 0; m < methods; ++m) {
        const double v = median(rate[o][m]);
        const char* order = o == 0 ? "camera" : "light";
        rows.push_back({w, h, order, names[m], v * 1e-6, v / limit});
        if (!opt.json)
          std::printf("%-13s %-7s %-36s %10.1f %8.0f%%\n", size.c_str(), order, names[m], v * 1e-6, 100.0 * v / limit);
      }
  }
  if (opt.json) {
    std::printf("{\"records_per_pass\": %zu, \"repeats\": %d, \"threads\": %d, \"rmw_limit\": [", opt.records,
                opt.repeats, threads);
    for (size_t i = 0; i < rmw.size(); ++i)
      std::printf("%s{\"size\": \"%s\", \"mrps\": %.3f}", i ? ", " : "", rmw[i].first.c_str(), rmw[i].second * 1e-6);
    std::printf("], \"results\": [");
    for (size_t i = 0; i < rows.size(); ++i)
      std::printf("%s\n  {\"width\": %d, \"height\": %d, \"order\": \"%s\", \"method\": \"%s\", \"mrps\": %.3f, "
                  "\"fraction_of_rmw\": %.4f}",
                  i ? "," : "", rows[i].w, rows[i].h, rows[i].order.c_str(), rows[i].method.c_str(), rows[i].mrps,
                  rows[i].fraction);
    std::printf("\n]}\n");
  }
  return 0;
}

}  // namespace rf
