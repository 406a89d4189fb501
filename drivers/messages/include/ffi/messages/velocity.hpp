#pragma once
// A planar body velocity: what a differential-drive base is commanded, and what its odometry reports.

namespace ffi::msg {

struct Velocity {
  double v = 0.0;      // m/s forward
  double omega = 0.0;  // rad/s counter-clockwise
};

}  // namespace ffi::msg
