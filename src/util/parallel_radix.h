// parallel_radix.h: a stable sort of (key, value) pairs by key on a WorkQueue's threads, for the
// native device's Morton order of a batch (DESIGN M7). Run as one job of one item, the sort
// left the other worker idle: 1.5 % of pt's instructions on cornell.xml (cachegrind), so about
// 3 % of a two-thread render's time.
//
// Most significant digit first, then least significant: the pairs are split into fixed parts
// (their number does not depend on the threads, so the result never does); each part counts
// the top digits of its keys, then scatters its pairs into their digits' buckets, parts in
// order, so that each bucket keeps the input order; each bucket is then sorted by the bits
// below the top digit (LSD passes). The result is the stable sort: equal keys keep their input
// order, as the one-pass LSD sort kept them.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rf {

class ParallelRadixSort {
 public:
  // 16 parts balance two to eight threads; the top digit is 8 bits.
  static constexpr uint32_t kParts = 16, kBuckets = 256;

  // Room for n pairs.
  void reserve(uint32_t n);
  // The caller writes its pairs here before sort().
  uint32_t* keys() { return m_keys[0].data(); }
  uint32_t* vals() { return m_vals[0].data(); }

  // Sorts the first n pairs (n within reserve()) by the low key_bits (1-32) bits of their keys.
  // `job(count, grain, body)` queues one job of the sort: body(begin, end) over items [0, count)
  // in chunks of `grain`, run after the jobs queued before it (rf::WorkQueue's order). Returns
  // at once with where the sorted values will be when the jobs have run.
  template <typename Job>
  const uint32_t* sort(uint32_t n, int key_bits, Job job);

  // The steps sort() queues, each over its own items (public for tests).
  void prepare(uint32_t n, int key_bits);
  void count_part(uint32_t part);
  void scatter_part(uint32_t part);
  void sort_bucket(uint32_t bucket);
  const uint32_t* sorted_vals() const { return m_vals[m_result].data(); }
  const uint32_t* sorted_keys() const { return m_keys[m_result].data(); }
  uint32_t parts() const { return m_parts; }

  // Host memory: both buffers of pairs and the parts' digit counts.
  size_t bytes() const;

 private:
  uint32_t m_n = 0, m_part = 1, m_parts = 0;
  int m_shift = 0;       // the bits below the top digit, sorted inside each bucket
  int m_passes = 0;      // LSD passes over them, each of m_width bits
  int m_width = 0;
  int m_result = 1;      // the buffer the sorted pairs end in
  uint32_t m_top_mask = 0;  // the top digit's bits, once shifted down
  std::vector<uint32_t> m_keys[2], m_vals[2];
  std::vector<uint32_t> m_count;  // [part * kBuckets + digit]: how many of the part's keys have it
  std::vector<uint32_t> m_start;  // [digit]: where the digit's bucket begins (kBuckets + 1 entries)
};

template <typename Job>
const uint32_t* ParallelRadixSort::sort(uint32_t n, int key_bits, Job job) {
  prepare(n, key_bits);
  if (n == 0) return sorted_vals();
  job(m_parts, 1, [this](uint32_t b, uint32_t e) {
    for (uint32_t p = b; p < e; ++p) count_part(p);
  });
  job(m_parts, 1, [this](uint32_t b, uint32_t e) {
    for (uint32_t p = b; p < e; ++p) scatter_part(p);
  });
  if (m_passes > 0)
    job(kBuckets, 8, [this](uint32_t b, uint32_t e) {
      for (uint32_t q = b; q < e; ++q) sort_bucket(q);
    });
  return sorted_vals();
}

}  // namespace rf
