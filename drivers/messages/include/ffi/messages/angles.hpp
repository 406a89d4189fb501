#pragma once
// The one angle-wrap function.

#include <cmath>

namespace ffi::msg {

// Radians wrapped to [-pi, pi].
inline double wrapAngle(double radians) { return std::remainder(radians, 2.0 * M_PI); }

}  // namespace ffi::msg
