// device.h: OpenCL platforms and devices: listing, choosing, and the context with its two
// queues (compute, and transfer for the record copies).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "device/cl_check.h"

namespace rf {

struct DeviceInfo {
  cl_platform_id platform = nullptr;
  cl_device_id id = nullptr;
  int index = 0;  // position in the global list `rayfilm devices` prints
  std::string platform_name;
  std::string name;
  std::string type;  // "GPU", "CPU", "accelerator", "other"
  std::string version;
  std::string driver;
  cl_uint compute_units = 0;
  uint64_t global_mem = 0;
  uint64_t max_alloc = 0;
  bool host_unified_memory = false;
  bool is_gpu = false;
};

// Thrown when the machine has no OpenCL platform at all (a user-fixable condition).
class NoOpenCLError : public std::runtime_error {
 public:
  NoOpenCLError();
};

std::vector<DeviceInfo> list_devices();

// RAII holders for OpenCL objects.
template <typename T, cl_int (*Release)(T)>
class ClHandle {
 public:
  ClHandle() = default;
  explicit ClHandle(T h) : m_h(h) {}
  ClHandle(const ClHandle&) = delete;
  ClHandle& operator=(const ClHandle&) = delete;
  ClHandle(ClHandle&& o) noexcept : m_h(o.m_h) { o.m_h = nullptr; }
  ClHandle& operator=(ClHandle&& o) noexcept {
    if (this != &o) {
      reset();
      m_h = o.m_h;
      o.m_h = nullptr;
    }
    return *this;
  }
  ~ClHandle() { reset(); }
  void reset(T h = nullptr) {
    if (m_h) Release(m_h);
    m_h = h;
  }
  T get() const { return m_h; }
  T* out() {
    reset();
    return &m_h;
  }
  explicit operator bool() const { return m_h != nullptr; }

 private:
  T m_h = nullptr;
};
using Mem = ClHandle<cl_mem, clReleaseMemObject>;
using Event = ClHandle<cl_event, clReleaseEvent>;
using Kernel = ClHandle<cl_kernel, clReleaseKernel>;
using Program = ClHandle<cl_program, clReleaseProgram>;
using Queue = ClHandle<cl_command_queue, clReleaseCommandQueue>;
using Context = ClHandle<cl_context, clReleaseContext>;

// Device time of a profiled command, in seconds (0 where profiling is unavailable).
double event_seconds(cl_event e);

class DeviceContext {
 public:
  explicit DeviceContext(const DeviceInfo& info);
  const DeviceInfo& info() const { return m_info; }
  cl_context context() const { return m_context.get(); }
  cl_command_queue compute() const { return m_compute.get(); }
  cl_command_queue transfer() const { return m_transfer.get(); }

  Mem create_buffer(size_t bytes, cl_mem_flags flags, const void* host = nullptr, const char* what = "buffer");
  // Allocated-and-tracked device memory, by category, for the summary.
  uint64_t bytes_allocated() const { return m_bytes; }

 private:
  DeviceInfo m_info;
  Context m_context;
  Queue m_compute;
  Queue m_transfer;
  uint64_t m_bytes = 0;
};

}  // namespace rf
