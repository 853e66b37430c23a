// parallel_radix.h: a stable sort of (key, value) pairs by key on a WorkQueue's threads, for the
// native device's Morton order of a batch (docs/design.md M7). Run as one job of one item, the sort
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
#include <stdexcept>
#include <vector>

namespace rf {

class ParallelRadixSort {
 public:
  // 16 parts balance two to eight threads; the top digit is 8 bits.
  static constexpr uint32_t kParts = 16, kBuckets = 256;

  // How n pairs with key_bits (1-32) key bits are split and sorted: a value the jobs carry, so
  // that queueing the next sort never changes what a running one reads.
  struct Plan {
    uint32_t n = 0, part = 1, parts = 0;
    int shift = 0;   // the bits below the top digit, sorted inside each bucket
    int passes = 0;  // the LSD passes over them, each of `width` bits (the last may be narrower)
    int width = 0;
    uint32_t top_mask = 0;  // the top digit's bits, once shifted down
    int result = 1;         // the buffer the sorted pairs end in
  };
  static Plan plan(uint32_t n, int key_bits);

  // Room for n pairs.
  void reserve(uint32_t n);
  // The caller writes its pairs here before the sort's first job runs.
  uint32_t* keys() { return m_keys[0].data(); }
  uint32_t* vals() { return m_vals[0].data(); }

  // Sorts the first n pairs (n within reserve()) by the low key_bits bits of their keys.
  // `job(count, grain, body)` queues one job of the sort: body(begin, end) over items [0, count)
  // in chunks of `grain`, run after the jobs queued before it (rf::WorkQueue's order). Returns
  // at once with where the sorted values will be when the jobs have run. A later sort may be
  // queued before these jobs run; it overwrites the pairs only when its own jobs run.
  template <typename Job>
  const uint32_t* sort(uint32_t n, int key_bits, Job job);

  // The steps sort() queues, each over its own items, in this order (public for tests).
  void count_part(const Plan& p, uint32_t part);
  void scatter_part(const Plan& p, uint32_t part);
  void sort_bucket(const Plan& p, uint32_t bucket);
  const uint32_t* sorted_vals(const Plan& p) const { return m_vals[p.result].data(); }
  const uint32_t* sorted_keys(const Plan& p) const { return m_keys[p.result].data(); }

  // Host memory: both buffers of pairs and the parts' digit counts.
  size_t bytes() const;

 private:
  std::vector<uint32_t> m_keys[2], m_vals[2];
  std::vector<uint32_t> m_count;  // [part * kBuckets + digit]: how many of the part's keys have it
  std::vector<uint32_t> m_start;  // [digit]: where the digit's bucket begins (kBuckets + 1 entries)
};

template <typename Job>
const uint32_t* ParallelRadixSort::sort(uint32_t n, int key_bits, Job job) {
  const Plan p = plan(n, key_bits);
  if (n > m_keys[0].size()) throw std::logic_error("ParallelRadixSort: more pairs than reserved");
  if (n == 0) return sorted_vals(p);
  job(p.parts, 1, [this, p](uint32_t b, uint32_t e) {
    for (uint32_t k = b; k < e; ++k) count_part(p, k);
  });
  job(p.parts, 1, [this, p](uint32_t b, uint32_t e) {
    for (uint32_t k = b; k < e; ++k) scatter_part(p, k);
  });
  if (p.passes > 0)
    job(kBuckets, 8, [this, p](uint32_t b, uint32_t e) {
      for (uint32_t q = b; q < e; ++q) sort_bucket(p, q);
    });
  return sorted_vals(p);
}

}  // namespace rf
