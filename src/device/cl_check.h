// cl_check.h: every OpenCL call goes through RF_CL_CHECK, which names the call, the error
// and the source location in the exception it throws.
#pragma once
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>

#include <string>

#include "device/device_error.h"

namespace rf {

const char* cl_error_name(cl_int err);
[[noreturn]] void throw_cl_error(cl_int err, const char* call, const char* file, int line);

}  // namespace rf

#define RF_CL_CHECK(call)                                                                \
  do {                                                                                   \
    cl_int rf_err_ = (call);                                                             \
    if (rf_err_ != CL_SUCCESS) ::rf::throw_cl_error(rf_err_, #call, __FILE__, __LINE__); \
  } while (0)

// For the create-style calls that return an object and report through an out-parameter.
#define RF_CL_CHECK_ERR(err, what)                                                    \
  do {                                                                                \
    if ((err) != CL_SUCCESS) ::rf::throw_cl_error((err), (what), __FILE__, __LINE__); \
  } while (0)
