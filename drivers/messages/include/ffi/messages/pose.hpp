#pragma once
// A pose in the plane (REP-103: x forward, y left, theta counter-clockwise from x).

namespace ffi::msg {

struct Pose2D {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad
};

}  // namespace ffi::msg
