// device_error.h: the exception every backend throws when its device or runtime fails (not
// when the user's input is wrong: that is std::invalid_argument).
#pragma once
#include <stdexcept>
#include <string>

namespace rf {

class DeviceError : public std::runtime_error {
 public:
  explicit DeviceError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace rf
