#include "device/device.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include <CL/cl_ext.h>

namespace rf {

NoOpenCLError::NoOpenCLError()
    : std::runtime_error(
          "no OpenCL platform found: install an OpenCL driver (on Debian: apt-get install pocl-opencl-icd for the "
          "CPU, or your GPU vendor's OpenCL ICD)") {}

static std::string device_string(cl_device_id d, cl_device_info what) {
  size_t n = 0;
  RF_CL_CHECK(clGetDeviceInfo(d, what, 0, nullptr, &n));
  std::string s(n, '\0');
  RF_CL_CHECK(clGetDeviceInfo(d, what, n, s.data(), nullptr));
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
  return s;
}

template <typename T>
static T device_value(cl_device_id d, cl_device_info what) {
  T v{};
  RF_CL_CHECK(clGetDeviceInfo(d, what, sizeof(T), &v, nullptr));
  return v;
}

std::vector<DeviceInfo> list_devices() {
  cl_uint np = 0;
  cl_int err = clGetPlatformIDs(0, nullptr, &np);
  if (err == CL_PLATFORM_NOT_FOUND_KHR || np == 0) throw NoOpenCLError();
  RF_CL_CHECK_ERR(err, "clGetPlatformIDs");
  std::vector<cl_platform_id> platforms(np);
  RF_CL_CHECK(clGetPlatformIDs(np, platforms.data(), nullptr));
  std::vector<DeviceInfo> out;
  for (cl_platform_id p : platforms) {
    size_t n = 0;
    RF_CL_CHECK(clGetPlatformInfo(p, CL_PLATFORM_NAME, 0, nullptr, &n));
    std::string pname(n, '\0');
    RF_CL_CHECK(clGetPlatformInfo(p, CL_PLATFORM_NAME, n, pname.data(), nullptr));
    while (!pname.empty() && pname.back() == '\0') pname.pop_back();
    cl_uint nd = 0;
    err = clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 0, nullptr, &nd);
    if (err == CL_DEVICE_NOT_FOUND || nd == 0) continue;
    RF_CL_CHECK_ERR(err, "clGetDeviceIDs");
    std::vector<cl_device_id> ids(nd);
    RF_CL_CHECK(clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, nd, ids.data(), nullptr));
    for (cl_device_id d : ids) {
      DeviceInfo di;
      di.platform = p;
      di.id = d;
      di.index = static_cast<int>(out.size());
      di.platform_name = pname;
      di.name = device_string(d, CL_DEVICE_NAME);
      di.version = device_string(d, CL_DEVICE_VERSION);
      di.driver = device_string(d, CL_DRIVER_VERSION);
      auto type = device_value<cl_device_type>(d, CL_DEVICE_TYPE);
      di.is_gpu = (type & CL_DEVICE_TYPE_GPU) != 0;
      di.type = di.is_gpu                             ? "GPU"
                : (type & CL_DEVICE_TYPE_CPU)         ? "CPU"
                : (type & CL_DEVICE_TYPE_ACCELERATOR) ? "accelerator"
                                                      : "other";
      di.compute_units = device_value<cl_uint>(d, CL_DEVICE_MAX_COMPUTE_UNITS);
      di.global_mem = device_value<cl_ulong>(d, CL_DEVICE_GLOBAL_MEM_SIZE);
      di.max_alloc = device_value<cl_ulong>(d, CL_DEVICE_MAX_MEM_ALLOC_SIZE);
      di.host_unified_memory = device_value<cl_bool>(d, CL_DEVICE_HOST_UNIFIED_MEMORY) != 0;
      out.push_back(di);
    }
  }
  if (out.empty()) throw NoOpenCLError();
  return out;
}

double event_seconds(cl_event e) {
  cl_ulong t0 = 0, t1 = 0;
  if (clGetEventProfilingInfo(e, CL_PROFILING_COMMAND_START, sizeof(t0), &t0, nullptr) != CL_SUCCESS) return 0.0;
  if (clGetEventProfilingInfo(e, CL_PROFILING_COMMAND_END, sizeof(t1), &t1, nullptr) != CL_SUCCESS) return 0.0;
  return t1 > t0 ? static_cast<double>(t1 - t0) * 1e-9 : 0.0;
}

DeviceContext::DeviceContext(const DeviceInfo& info) : m_info(info) {
  cl_int err = CL_SUCCESS;
  cl_context_properties props[] = {CL_CONTEXT_PLATFORM, reinterpret_cast<cl_context_properties>(info.platform), 0};
  m_context.reset(clCreateContext(props, 1, &info.id, nullptr, nullptr, &err));
  RF_CL_CHECK_ERR(err, "clCreateContext");
  m_compute.reset(clCreateCommandQueue(m_context.get(), info.id, CL_QUEUE_PROFILING_ENABLE, &err));
  RF_CL_CHECK_ERR(err, "clCreateCommandQueue(compute)");
  m_transfer.reset(clCreateCommandQueue(m_context.get(), info.id, CL_QUEUE_PROFILING_ENABLE, &err));
  RF_CL_CHECK_ERR(err, "clCreateCommandQueue(transfer)");
}

Mem DeviceContext::create_buffer(size_t bytes, cl_mem_flags flags, const void* host, const char* what) {
  if (bytes == 0) bytes = 16;  // OpenCL forbids empty buffers; keep a valid handle
  if (bytes > m_info.max_alloc)
    throw DeviceError(std::string("device buffer '") + what + "' needs " + std::to_string(bytes >> 20) +
                      " MiB, more than the device's largest allocation (" + std::to_string(m_info.max_alloc >> 20) +
                      " MiB)");
  cl_int err = CL_SUCCESS;
  Mem m(clCreateBuffer(m_context.get(), flags, bytes, const_cast<void*>(host), &err));
  if (err != CL_SUCCESS)
    throw DeviceError(std::string("could not allocate device buffer '") + what + "' of " + std::to_string(bytes >> 20) +
                      " MiB: " + cl_error_name(err));
  m_bytes += bytes;
  return m;
}

}  // namespace rf
