// opencl_backend.h: the backend for any OpenCL device (a GPU, or the CPU through PoCL): the
// kernels of src/kernels/ on the scene's buffers, the Morton sort on the device, and staging
// slots that are copied (a discrete GPU) or mapped (shared memory) to the host
// (docs/pipeline.md).
#pragma once
#include <memory>

#include "device/backend.h"
#include "device/device.h"

namespace rf {

// An OpenCL device as list_all_devices() describes it.
DeviceDesc describe_opencl_device(const DeviceInfo& info);

std::unique_ptr<Backend> make_opencl_backend(const DeviceDesc& desc, const DeviceInfo& info);

}  // namespace rf
