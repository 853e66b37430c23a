// index_source.h: where a device's next batch of sample indices comes from. One render's
// indices are one range; a device takes the next piece of it when it starts a batch, so that
// several devices (render/multi_device.h) or MPI ranks (app/mpi.h) share a render in proportion
// to their speed, and the pieces are disjoint whoever takes them (docs/distributed.md).
#pragma once
#include <atomic>
#include <cstdint>

#include "util/index_range.h"

namespace rf {

class IndexSource {
 public:
  virtual ~IndexSource() = default;
  // The next at most `want` indices to render (want >= 1), or false when none are left or the
  // source was closed. Safe to call from several threads at once.
  virtual bool next(uint32_t want, IndexRange* r) = 0;
  // Hands out nothing more (the render was stopped, a device failed).
  virtual void close() = 0;
};

// The indices [begin, end) in increasing order, each piece to the first who asks.
class RangeQueue final : public IndexSource {
 public:
  RangeQueue(uint64_t begin, uint64_t end) : m_next(begin), m_end(end) {}
  bool next(uint32_t want, IndexRange* r) override;
  void close() override { m_closed.store(true); }
  // The indices handed out so far end here.
  uint64_t position() const { return m_next.load(); }

 private:
  std::atomic<uint64_t> m_next;
  uint64_t m_end;
  std::atomic<bool> m_closed{false};
};

}  // namespace rf
