#include "util/parallel_radix.h"

#include <algorithm>
#include <stdexcept>

namespace rf {

ParallelRadixSort::Plan ParallelRadixSort::plan(uint32_t n, int key_bits) {
  if (key_bits < 1 || key_bits > 32) throw std::logic_error("ParallelRadixSort: key bits outside 1-32");
  Plan p;
  p.n = n;
  p.part = std::max<uint32_t>(1, (n + kParts - 1) / kParts);
  p.parts = (n + p.part - 1) / p.part;
  p.shift = std::max(0, key_bits - 8);
  p.passes = (p.shift + 7) / 8;
  p.width = p.passes > 0 ? (p.shift + p.passes - 1) / p.passes : 0;
  const int top = key_bits - p.shift;  // 1-8
  p.top_mask = (1u << top) - 1u;
  // the scatter writes buffer 1; each LSD pass then moves the pairs to the other buffer
  p.result = p.passes % 2 == 1 ? 0 : 1;
  return p;
}

void ParallelRadixSort::reserve(uint32_t n) {
  for (int b = 0; b < 2; ++b) {
    m_keys[b].resize(n);
    m_vals[b].resize(n);
  }
  m_count.assign(static_cast<size_t>(kParts) * kBuckets, 0);
  m_start.assign(kBuckets + 1, 0);
}

size_t ParallelRadixSort::bytes() const {
  return (m_keys[0].size() + m_keys[1].size() + m_vals[0].size() + m_vals[1].size() + m_count.size() +
          m_start.size()) *
         sizeof(uint32_t);
}

void ParallelRadixSort::count_part(const Plan& p, uint32_t part) {
  uint32_t* count = &m_count[static_cast<size_t>(part) * kBuckets];
  std::fill(count, count + kBuckets, 0u);
  const uint32_t* keys = m_keys[0].data();
  const uint32_t b = part * p.part, e = std::min(p.n, b + p.part);
  for (uint32_t i = b; i < e; ++i) count[(keys[i] >> p.shift) & p.top_mask] += 1;
}

void ParallelRadixSort::scatter_part(const Plan& p, uint32_t part) {
  // where this part's keys of each digit go: after all keys of smaller digits, and after the
  // keys of the same digit in the parts before it
  uint32_t at[kBuckets];
  uint32_t run = 0;
  for (uint32_t d = 0; d < kBuckets; ++d) {
    uint32_t before = 0, total = 0;
    for (uint32_t q = 0; q < p.parts; ++q) {
      const uint32_t c = m_count[static_cast<size_t>(q) * kBuckets + d];
      before += q < part ? c : 0u;
      total += c;
    }
    if (part == 0) m_start[d] = run;  // for sort_bucket, which runs after every part's scatter
    at[d] = run + before;
    run += total;
  }
  if (part == 0) m_start[kBuckets] = run;
  const uint32_t *keys = m_keys[0].data(), *vals = m_vals[0].data();
  uint32_t *to_keys = m_keys[1].data(), *to_vals = m_vals[1].data();
  const uint32_t b = part * p.part, e = std::min(p.n, b + p.part);
  for (uint32_t i = b; i < e; ++i) {
    const uint32_t to = at[(keys[i] >> p.shift) & p.top_mask]++;
    to_keys[to] = keys[i];
    to_vals[to] = vals[i];
  }
}

void ParallelRadixSort::sort_bucket(const Plan& p, uint32_t bucket) {
  const uint32_t b = m_start[bucket], e = m_start[bucket + 1];
  int from = 1;
  for (int pass = 0; pass < p.passes; ++pass, from ^= 1) {
    const int shift = pass * p.width, width = std::min(p.width, p.shift - shift);
    const uint32_t mask = (1u << width) - 1u;
    const uint32_t *keys = m_keys[from].data(), *vals = m_vals[from].data();
    uint32_t *to_keys = m_keys[from ^ 1].data(), *to_vals = m_vals[from ^ 1].data();
    uint32_t count[kBuckets + 1] = {};
    for (uint32_t i = b; i < e; ++i) count[((keys[i] >> shift) & mask) + 1] += 1;
    count[0] = b;
    for (uint32_t d = 0; d < mask + 1; ++d) count[d + 1] += count[d];
    for (uint32_t i = b; i < e; ++i) {
      const uint32_t to = count[(keys[i] >> shift) & mask]++;
      to_keys[to] = keys[i];
      to_vals[to] = vals[i];
    }
  }
}

}  // namespace rf
