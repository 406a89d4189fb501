#pragma once
// The one place where the robot's messages (ffi/messages/) become session rows and back. A row adds what
// storage needs (the id the writer assigns, an operator command's source); nothing else differs.

#include <string>
#include <utility>

#include "ffi/mapformat/session_records.hpp"
#include "ffi/messages/laser_scan.hpp"
#include "ffi/messages/odometry.hpp"
#include "ffi/messages/velocity.hpp"

namespace ffi::mapformat {

inline LaserScan toRow(const msg::LaserScan& m) {
  return {0, m.stamp_ns, m.angle_min, m.angle_increment, m.range_min, m.range_max, m.ranges};
}
inline msg::LaserScan toMessage(const LaserScan& r) {
  return {r.stamp_ns, r.angle_min, r.angle_increment, r.range_min, r.range_max, r.ranges};
}

inline OdometrySample toRow(const msg::Odometry& m) { return {0, m.stamp_ns, m.x, m.y, m.theta, m.v, m.omega}; }
inline msg::Odometry toMessage(const OdometrySample& r) { return {r.stamp_ns, r.x, r.y, r.theta, r.v, r.omega}; }

inline VelocityCommand toRow(Nanoseconds stamp_ns, const msg::Velocity& m, std::string source) {
  return {0, stamp_ns, m.v, m.omega, std::move(source)};
}
inline msg::Velocity toMessage(const VelocityCommand& r) { return {r.v, r.omega}; }

}  // namespace ffi::mapformat
