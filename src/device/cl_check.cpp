#include "device/cl_check.h"

#include <sstream>

#include <CL/cl_ext.h>

namespace rf {

const char* cl_error_name(cl_int err) {
  switch (err) {
#define RF_E(x) \
  case x:       \
    return #x;
    RF_E(CL_DEVICE_NOT_FOUND)
    RF_E(CL_DEVICE_NOT_AVAILABLE)
    RF_E(CL_COMPILER_NOT_AVAILABLE) RF_E(CL_MEM_OBJECT_ALLOCATION_FAILURE) RF_E(CL_OUT_OF_RESOURCES)
        RF_E(CL_OUT_OF_HOST_MEMORY) RF_E(CL_PROFILING_INFO_NOT_AVAILABLE) RF_E(CL_MEM_COPY_OVERLAP)
            RF_E(CL_BUILD_PROGRAM_FAILURE) RF_E(CL_MAP_FAILURE) RF_E(CL_INVALID_VALUE) RF_E(CL_INVALID_DEVICE_TYPE)
                RF_E(CL_INVALID_PLATFORM) RF_E(CL_INVALID_DEVICE) RF_E(CL_INVALID_CONTEXT)
                    RF_E(CL_INVALID_QUEUE_PROPERTIES) RF_E(CL_INVALID_COMMAND_QUEUE) RF_E(CL_INVALID_HOST_PTR)
                        RF_E(CL_INVALID_MEM_OBJECT) RF_E(CL_INVALID_BINARY) RF_E(CL_INVALID_BUILD_OPTIONS)
                            RF_E(CL_INVALID_PROGRAM) RF_E(CL_INVALID_PROGRAM_EXECUTABLE) RF_E(CL_INVALID_KERNEL_NAME)
                                RF_E(CL_INVALID_KERNEL) RF_E(CL_INVALID_ARG_INDEX) RF_E(CL_INVALID_ARG_VALUE)
                                    RF_E(CL_INVALID_ARG_SIZE) RF_E(CL_INVALID_KERNEL_ARGS)
                                        RF_E(CL_INVALID_WORK_DIMENSION) RF_E(CL_INVALID_WORK_GROUP_SIZE)
                                            RF_E(CL_INVALID_WORK_ITEM_SIZE) RF_E(CL_INVALID_GLOBAL_OFFSET)
                                                RF_E(CL_INVALID_EVENT_WAIT_LIST) RF_E(CL_INVALID_EVENT)
                                                    RF_E(CL_INVALID_OPERATION) RF_E(CL_INVALID_BUFFER_SIZE)
                                                        RF_E(CL_INVALID_GLOBAL_WORK_SIZE)
                                                            RF_E(CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST)
#undef RF_E
                                                                case CL_PLATFORM_NOT_FOUND_KHR : return "CL_PLATFORM_NOT_FOUND_KHR";
    default:
      return "unknown OpenCL error";
  }
}

void throw_cl_error(cl_int err, const char* call, const char* file, int line) {
  std::ostringstream os;
  os << "OpenCL call failed: " << call << " returned " << cl_error_name(err) << " (" << err << ") at " << file << ":"
     << line;
  throw DeviceError(os.str());
}

}  // namespace rf
