// scene_error.h: the error every scene reader throws for bad input.
#pragma once
#include <stdexcept>
#include <string>

namespace rf {

// A user error in a scene file or an asset it names; what() starts with "FILE:LINE: " (or
// "FILE: " where no line applies) and is one line.
class SceneError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace rf
