#include "device/opencl_sort.h"

#include <algorithm>

#include "device/backend.h"
#include "device/program.h"

namespace rf {
namespace {

int ceil_log2(int v) {
  int m = 0;
  while ((1 << m) < v) ++m;
  return m;
}

}  // namespace

MortonSorter::MortonSorter(DeviceContext& ctx, cl_program prog, uint32_t capacity, int width, int height)
    : m_ctx(ctx) {
  m_keys_k = create_kernel(prog, "camera_sample_keys");
  m_count_k = create_kernel(prog, "radix_count");
  m_scan_k = create_kernel(prog, "radix_scan");
  m_scatter_k = create_kernel(prog, "radix_scatter");
  const size_t bytes = static_cast<size_t>(capacity) * sizeof(cl_uint);
  for (int i = 0; i < 2; ++i) {
    m_keys[i] = ctx.create_buffer(bytes, CL_MEM_READ_WRITE, nullptr, "sort keys");
    m_vals[i] = ctx.create_buffer(bytes, CL_MEM_READ_WRITE, nullptr, "sort values");
  }
  m_max_blocks = std::max<uint32_t>(1, capacity / 256);
  m_max_blocks = std::min<uint32_t>(m_max_blocks, 4096);
  m_hist = ctx.create_buffer(16u * m_max_blocks * sizeof(cl_uint), CL_MEM_READ_WRITE, nullptr, "sort histogram");
  m_bytes = 4 * bytes + 16u * m_max_blocks * sizeof(cl_uint);
  m_key_bits = std::max(2, 2 * ceil_log2(std::max(width, height)));
  size_t max_wg = 1;
  RF_CL_CHECK(clGetDeviceInfo(ctx.info().id, CL_DEVICE_MAX_WORK_GROUP_SIZE, sizeof(max_wg), &max_wg, nullptr));
  m_scan_local = std::min<size_t>(256, pow2_floor(max_wg));
}

void MortonSorter::enqueue(cl_kernel k, size_t n, StageEvents& events) {
  Event e;
  enqueue_items(m_ctx.compute(), k, n, e.out());
  events.push_back({std::move(e), "morton sort"});
}

cl_mem MortonSorter::sort(uint64_t base, uint32_t count, uint32_t seed, int random_image, int width, int height,
                          StageEvents& events) {
  cl_command_queue q = m_ctx.compute();
  cl_ulong b = base;
  cl_mem k0 = m_keys[0].get(), v0 = m_vals[0].get();
  set_args(m_keys_k.get(), b, count, seed, random_image, width, height, k0, v0);
  enqueue(m_keys_k.get(), count, events);
  uint32_t blocks = std::min<uint32_t>(m_max_blocks, std::max<uint32_t>(1, count / 256));
  uint32_t block_size = (count + blocks - 1) / blocks;
  blocks = (count + block_size - 1) / block_size;
  cl_mem hist = m_hist.get();
  int cur = 0;
  for (int shift = 0; shift < m_key_bits; shift += 4) {
    cl_mem kin = m_keys[cur].get(), vin = m_vals[cur].get();
    cl_mem kout = m_keys[1 - cur].get(), vout = m_vals[1 - cur].get();
    cl_uint sh = static_cast<cl_uint>(shift);
    set_args(m_count_k.get(), kin, count, block_size, blocks, sh, hist);
    enqueue(m_count_k.get(), blocks, events);
    cl_uint n = 16u * blocks;
    set_args(m_scan_k.get(), hist, n);
    set_local_arg(m_scan_k.get(), 2, m_scan_local * sizeof(cl_uint));
    size_t g = m_scan_local;
    Event e;
    RF_CL_CHECK(clEnqueueNDRangeKernel(q, m_scan_k.get(), 1, nullptr, &g, &g, 0, nullptr, e.out()));
    events.push_back({std::move(e), "morton sort"});
    set_args(m_scatter_k.get(), kin, vin, count, block_size, blocks, sh, hist, kout, vout);
    enqueue(m_scatter_k.get(), blocks, events);
    cur = 1 - cur;
  }
  return m_vals[cur].get();
}

}  // namespace rf
