#pragma once
// Hand-made 2D LiDAR scans for the repeat tests: 360 beams, one per degree from -180 degrees.

#include <cmath>
#include <limits>

#include "ffi/messages/laser_scan.hpp"

namespace ffi::test {

// `range(angle)` per beam (radians, robot frame); +inf is "nothing within range" (REP-117).
template <class F>
msg::LaserScan makeScan(F range) {
  msg::LaserScan s;
  s.angle_min = -M_PI;
  s.angle_increment = M_PI / 180.0;
  s.range_min = 0.05;
  s.range_max = 20.0;
  for (int i = 0; i < 360; ++i) s.ranges.push_back(static_cast<float>(range(s.angle_min + i * s.angle_increment)));
  return s;
}

inline msg::LaserScan openScan() { return makeScan([](double) { return std::numeric_limits<double>::infinity(); }); }

// A straight wall along the robot's left (+y), `distance_m` from its centre, seen by 720 beams half a
// degree apart (range 0.05 to 10 m); beams that would meet it nearly edge-on (sin(angle) <= 0.05) see
// nothing.
inline msg::LaserScan wallOnTheLeft(double distance_m) {
  msg::LaserScan wall;
  wall.angle_min = -M_PI;
  wall.angle_increment = M_PI / 360.0;
  wall.range_min = 0.05;
  wall.range_max = 10.0;
  for (int i = 0; i < 720; ++i) {
    const double a = wall.angle_min + i * wall.angle_increment;
    wall.ranges.push_back(std::sin(a) > 0.05 ? static_cast<float>(distance_m / std::sin(a)) : std::numeric_limits<float>::infinity());
  }
  return wall;
}

}  // namespace ffi::test
