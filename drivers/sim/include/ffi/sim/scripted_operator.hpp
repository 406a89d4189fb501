#pragma once
// The operator who drives the teach path in the simulator: pure pursuit towards a point `lookahead_m`
// ahead on the path, slower in turns, stopping at the last waypoint.

#include <vector>

#include "ffi/sim/base_simulator.hpp"

namespace ffi::sim {

struct OperatorConfig {
  double cruise_speed = 0.5;    // m/s
  double lookahead_m = 0.8;     // pure-pursuit lookahead
  double goal_tolerance_m = 0.1;
  double max_turn_rate = 1.0;   // rad/s
};

struct OperatorCommand {
  double v = 0.0, omega = 0.0;
  bool done = false;  // reached the end of the path
};

class ScriptedOperator {
 public:
  ScriptedOperator(std::vector<Vec2> path, OperatorConfig config = {});
  OperatorCommand next(const Pose& pose);
  double progress() const;  // 0..1 along the path

 private:
  std::vector<Vec2> path_;
  std::vector<double> cumulative_;  // arc length at each waypoint
  OperatorConfig config_;
  double s_ = 0.0;  // arc length of the projection of the robot onto the path
};

}  // namespace ffi::sim
