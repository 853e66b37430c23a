// native_backend.h: the native CPU device: the host's cores run the integrators' shared code
// (src/shared/, compiled by the host compiler for the host's instruction set) over chunks of a
// pass, with Embree answering the ray queries, and write records straight into host memory
// for the same record pipeline and film as the OpenCL devices (docs/devices.md).
#pragma once
#include <memory>

#include "device/backend.h"

namespace rf {

// The native device as list_all_devices() describes it (`threads` 0: every core).
DeviceDesc describe_native_device(int threads = 0);

std::unique_ptr<Backend> make_native_backend(const DeviceDesc& desc, int threads);

}  // namespace rf
