// film_bench: host film contribution throughput (records/s) by image size, page size and
// record order: the CPU side of DESIGN M6/M9. Run: build/bench/film_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "film/film.h"
#include "shared/rf_morton.h"
#include "shared/rf_record.h"
#include "shared/rf_sobol.h"

namespace {

// Records as a batch of whole-image Sobol samples produces them; optionally in Morton order.
std::vector<float4> make_records(int w, int h, size_t n, bool morton) {
  std::vector<float4> r(n);
  std::vector<std::pair<uint32_t, uint32_t>> keyed(n);
  for (size_t i = 0; i < n; ++i) {
    float2 p = image_position(i, 1, 0, w, h);
    uint32_t x = image_pixel(p.x, w), y = image_pixel(p.y, h);
    keyed[i] = {morton ? morton_encode(x, y) : static_cast<uint32_t>(i), record_pack_pixel(x, y)};
  }
  if (morton) std::sort(keyed.begin(), keyed.end());
  for (size_t i = 0; i < n; ++i) r[i] = make_float4(0.5f, 0.25f, 0.125f, as_float(keyed[i].second));
  return r;
}

void BM_Contribute(benchmark::State& st) {
  const int side = static_cast<int>(st.range(0));
  const bool huge = st.range(1) != 0, morton = st.range(2) != 0;
  const size_t n = size_t{1} << 20;
  rf::MemoryFilm film(side, side, huge);
  auto recs = make_records(side, side, n, morton);
  film.contribute(recs.data(), recs.size());  // touch the pages once, outside the timing
  for (auto _ : st) benchmark::DoNotOptimize(film.contribute(recs.data(), recs.size()));
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations() * n));
  st.SetLabel(std::string(huge ? "2MB pages" : "4KB pages") + (morton ? ", Morton order" : ", index order"));
}

}  // namespace

BENCHMARK(BM_Contribute)
    ->ArgsProduct({{512, 4096, 16384}, {0, 1}, {0, 1}})
    ->ArgNames({"side", "huge", "morton"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
