#pragma once
// Time on a robot's clock: integer nanoseconds (a sensor's capture time, a command's send time).

#include <cstdint>

namespace ffi::msg {

using Nanoseconds = std::int64_t;

inline constexpr double seconds(Nanoseconds t) { return static_cast<double>(t) * 1e-9; }

}  // namespace ffi::msg
