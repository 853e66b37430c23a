#include "film/film.h"

#include <sys/mman.h>

#include <cmath>
#include <new>
#include <stdexcept>

namespace rf {

Film::Film(int width, int height, bool huge_pages) : m_width(width), m_height(height) {
  if (width < 1 || height < 1) throw std::invalid_argument("film size must be positive");
  m_bytes = static_cast<size_t>(width) * static_cast<size_t>(height) * sizeof(float4);
  // Anonymous mappings are zero-filled lazily, so a 16384^2 film costs only what is touched.
  void* p = mmap(nullptr, m_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(p, m_bytes, huge_pages ? MADV_HUGEPAGE : MADV_NOHUGEPAGE);
#endif
  m_pixels = static_cast<float4*>(p);
}

Film::~Film() { munmap(m_pixels, m_bytes); }

ContributeStats Film::contribute(const float4* records, size_t count) {
  ContributeStats st;
  const uint32_t w = static_cast<uint32_t>(m_width), h = static_cast<uint32_t>(m_height);
  for (size_t i = 0; i < count; ++i) {
    const float4 r = records[i];
    const uint32_t bits = as_uint(r.w);
    if (bits == RF_RECORD_EMPTY_BITS) {
      ++st.empty;
      continue;
    }
    const uint32_t x = bits & 0xFFFFu, y = bits >> 16;
    if (x >= w || y >= h) {
      ++st.rejected_coords;
      continue;
    }
    if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z)) {
      ++st.rejected_nonfinite;
      continue;
    }
    if (r.x == 0.0f && r.y == 0.0f && r.z == 0.0f) {
      ++st.zero;
      continue;
    }
    float4& px = m_pixels[static_cast<size_t>(y) * w + x];
    px.x += r.x;
    px.y += r.y;
    px.z += r.z;
    ++st.added;
  }
  return st;
}

void Film::add_image(const float* rgba) {
  const size_t n = static_cast<size_t>(m_width) * m_height;
  for (size_t i = 0; i < n; ++i) {
    m_pixels[i].x += rgba[4 * i + 0];
    m_pixels[i].y += rgba[4 * i + 1];
    m_pixels[i].z += rgba[4 * i + 2];
  }
}

void Film::merge(const Film& o) {
  if (o.m_width != m_width || o.m_height != m_height) throw std::invalid_argument("film sizes differ");
  add_image(reinterpret_cast<const float*>(o.m_pixels));
  m_paths[0] += o.m_paths[0];
  m_paths[1] += o.m_paths[1];
}

double Film::scale() const {
  // Camera and light records share one film and one factor (DESIGN section 4): a film holds
  // either kind alone, or both in equal numbers (IBPT traces one light path per camera path,
  // and its MIS weights split the work between them).
  uint64_t n = m_paths[0] > 0 ? m_paths[0] : m_paths[1];
  return n > 0 ? static_cast<double>(m_width) * static_cast<double>(m_height) / static_cast<double>(n) : 0.0;
}

float3 Film::value(int x, int y) const {
  const float4& s = sum(x, y);
  const float k = static_cast<float>(scale());
  return make_float3(s.x * k, s.y * k, s.z * k);
}

}  // namespace rf
