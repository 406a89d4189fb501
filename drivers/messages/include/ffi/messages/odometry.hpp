#pragma once
// Wheel odometry: the pose in the odometry frame and the body velocity, stamped.

#include "ffi/messages/pose.hpp"
#include "ffi/messages/time.hpp"

namespace ffi::msg {

struct Odometry {
  Nanoseconds stamp_ns = 0;
  double x = 0.0, y = 0.0, theta = 0.0;  // m, m, rad (odometry frame)
  double v = 0.0, omega = 0.0;           // m/s, rad/s (body frame)

  Pose2D pose() const { return {x, y, theta}; }
};

}  // namespace ffi::msg
