#pragma once
// A camera image with its capture time. Needs OpenCV's core (link opencv_core).

#include <opencv2/core.hpp>

#include "ffi/messages/time.hpp"

namespace ffi::msg {

struct TimedImage {
  Nanoseconds stamp_ns = 0;  // capture time on the driver's clock
  cv::Mat image;             // 8-bit BGR or grey
};

}  // namespace ffi::msg
