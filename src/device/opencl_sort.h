// opencl_sort.h: the Morton-order sort of a batch's camera samples on an OpenCL device
// (docs/design.md M7; the kernels are in src/kernels/rf_sort.cl, docs/pipeline.md describes them).
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "device/device.h"

namespace rf {

// A kernel's completion event with the stage it belongs to, for per-stage device time.
struct StageEvent {
  Event event;
  const char* stage;
};
using StageEvents = std::vector<StageEvent>;

// Buffers and kernels, reused batch after batch.
class MortonSorter {
 public:
  MortonSorter(DeviceContext& ctx, cl_program prog, uint32_t capacity, int width, int height);
  size_t bytes() const { return m_bytes; }

  // Enqueues key generation and the sort of batch [base, base+count); returns the buffer
  // holding the sample order (local indices in Morton order).
  cl_mem sort(uint64_t base, uint32_t count, uint32_t seed, int random_image, int width, int height,
              StageEvents& events);

 private:
  void enqueue(cl_kernel k, size_t n, StageEvents& events);
  DeviceContext& m_ctx;
  Kernel m_keys_k, m_count_k, m_scan_k, m_scatter_k;
  Mem m_keys[2], m_vals[2], m_hist;
  uint32_t m_max_blocks = 1;
  int m_key_bits = 2;
  size_t m_scan_local = 1;
  size_t m_bytes = 0;
};

}  // namespace rf
