#pragma once
// Pinhole intrinsics with OpenCV's distortion vector (k1, k2, p1, p2[, k3 ...]).

#include <vector>

namespace ffi::msg {

struct CameraIntrinsics {
  int width = 640, height = 480;                  // pixels
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // pixels
  std::vector<double> distortion;
};

}  // namespace ffi::msg
