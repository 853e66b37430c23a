#include "film/film.h"

#include <sys/mman.h>

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>
#include <vector>

#include "util/work_queue.h"

namespace rf {

Film::Film(int width, int height) : m_width(width), m_height(height) {
  if (width < 1 || height < 1) throw std::invalid_argument("film size must be positive");
}

double Film::scale() const {
  // Camera and light records share one film and one factor (docs/design.md section 4): a film holds
  // either kind alone, or both in equal numbers (IBPT traces one light path per camera path,
  // and its MIS weights split the work between them).
  uint64_t n = m_paths[0] > 0 ? m_paths[0] : m_paths[1];
  return n > 0 ? static_cast<double>(m_width) * static_cast<double>(m_height) / static_cast<double>(n) : 0.0;
}

void Film::add_rows(int y0, int y1, const float4* sums) {
  constexpr size_t kChunk = 1 << 16;
  std::vector<float4> records;
  records.reserve(kChunk);
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < m_width; ++x) {
      const float4& v = sums[static_cast<size_t>(y - y0) * m_width + x];
      if (v.x == 0.0f && v.y == 0.0f && v.z == 0.0f) continue;
      records.push_back(record_make(make_float3(v.x, v.y, v.z), static_cast<uint>(x), static_cast<uint>(y)));
      if (records.size() == kChunk) {
        contribute(records.data(), records.size());
        records.clear();
      }
    }
  if (!records.empty()) contribute(records.data(), records.size());
}

MemoryFilm::MemoryFilm(int width, int height, bool huge_pages, int threads)
    : Film(width, height), m_huge_pages(huge_pages), m_threads(threads < 1 ? 1 : threads) {
  m_bytes = static_cast<size_t>(width) * static_cast<size_t>(height) * sizeof(float4);
  // Anonymous mappings are zero-filled lazily, so a 16384^2 film costs only what is touched.
  void* p = mmap(nullptr, m_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(p, m_bytes, huge_pages ? MADV_HUGEPAGE : MADV_NOHUGEPAGE);
#endif
  m_pixels = static_cast<float4*>(p);
  if (m_threads > 1) m_queue = std::make_unique<WorkQueue>(m_threads, "the film's threads");
}

MemoryFilm::~MemoryFilm() { munmap(m_pixels, m_bytes); }

ContributeStats MemoryFilm::contribute(const float4* records, size_t count) {
  const PixelSums img = pixel_sums();
  if (!m_queue || count < 4096) return scatter_part(img, records, count, 0, 1);
  // One job, one chunk per part: the threads share the list, each adds its own rows.
  std::vector<ContributeStats> parts(static_cast<size_t>(m_threads));
  const int n = m_threads;
  m_queue->wait(m_queue->submit(static_cast<uint32_t>(n), 1, [&](uint32_t b, uint32_t e, int) {
    for (uint32_t p = b; p < e; ++p) parts[p] = scatter_part(img, records, count, static_cast<int>(p), n);
  }));
  ContributeStats st;
  for (const ContributeStats& s : parts) st.merge(s);
  return st;
}

void MemoryFilm::add_image(const float* rgba) {
  const size_t n = static_cast<size_t>(m_width) * m_height;
  for (size_t i = 0; i < n; ++i) {
    m_pixels[i].x += rgba[4 * i + 0];
    m_pixels[i].y += rgba[4 * i + 1];
    m_pixels[i].z += rgba[4 * i + 2];
  }
}

void MemoryFilm::add_rows(int y0, int y1, const float4* sums) {
  float4* p = m_pixels + static_cast<size_t>(y0) * m_width;
  const size_t n = static_cast<size_t>(y1 - y0) * m_width;
  for (size_t i = 0; i < n; ++i) {
    p[i].x += sums[i].x;
    p[i].y += sums[i].y;
    p[i].z += sums[i].z;
  }
}

void MemoryFilm::read_rows(int y0, int y1, float4* out) const {
  std::memcpy(out, m_pixels + static_cast<size_t>(y0) * m_width,
              static_cast<size_t>(y1 - y0) * m_width * sizeof(float4));
}

void MemoryFilm::merge(const MemoryFilm& o) {
  if (o.m_width != m_width || o.m_height != m_height) throw std::invalid_argument("film sizes differ");
  add_image(reinterpret_cast<const float*>(o.m_pixels));
  m_paths[0] += o.m_paths[0];
  m_paths[1] += o.m_paths[1];
}

float3 MemoryFilm::value(int x, int y) const {
  const float4& s = sum(x, y);
  const float k = static_cast<float>(scale());
  return make_float3(s.x * k, s.y * k, s.z * k);
}

MemoryFilm::Residency MemoryFilm::residency() const {
  Residency r;
  FILE* f = std::fopen("/proc/self/smaps", "r");
  if (!f) return r;
  const uintptr_t base = reinterpret_cast<uintptr_t>(m_pixels);
  char line[512];
  bool inside = false;
  while (std::fgets(line, sizeof line, f)) {
    uintptr_t lo, hi;
    char c;
    if (std::sscanf(line, "%" SCNxPTR "-%" SCNxPTR "%c", &lo, &hi, &c) == 3 && c == ' ') {
      inside = lo >= base && hi <= base + m_bytes;  // the film's mapping (split or not)
      continue;
    }
    size_t kb;
    if (!inside) continue;
    if (std::sscanf(line, "Rss: %zu kB", &kb) == 1) r.resident += kb * 1024;
    if (std::sscanf(line, "AnonHugePages: %zu kB", &kb) == 1) r.huge += kb * 1024;
  }
  std::fclose(f);
  return r;
}

std::string MemoryFilm::storage() const {
  char buf[160];
  const Residency r = residency();
  std::snprintf(buf, sizeof buf, "in memory, %.0f MiB resident, %.0f%% of it in 2 MB pages%s, %d thread%s",
                r.resident / 1048576.0, r.resident ? 100.0 * static_cast<double>(r.huge) / r.resident : 0.0,
                m_huge_pages ? "" : " (--no-huge-pages)", m_threads, m_threads == 1 ? "" : "s");
  return buf;
}

}  // namespace rf
