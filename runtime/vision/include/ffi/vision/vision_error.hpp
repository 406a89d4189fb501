#pragma once

#include <stdexcept>
#include <string>

namespace ffi::vision {

// A configuration or model problem the user must fix (missing model, wrong model, bad parameter).
// The message names the file or parameter and says what to do.
class VisionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ffi::vision
