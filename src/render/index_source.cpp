#include "render/index_source.h"

#include <algorithm>

namespace rf {

bool RangeQueue::next(uint32_t want, IndexRange* r) {
  uint64_t at = m_next.load();
  for (;;) {
    if (m_closed.load() || at >= m_end) return false;
    const uint64_t to = at + std::min<uint64_t>(want, m_end - at);
    if (m_next.compare_exchange_weak(at, to)) {
      *r = {at, to};
      return true;
    }
  }
}

}  // namespace rf
