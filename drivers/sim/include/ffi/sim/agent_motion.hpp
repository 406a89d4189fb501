#pragma once
// Where a dynamic agent is at a given time: walking its waypoints at its speed, pausing at each
// waypoint, looping or stopping at the last one, optionally starting only when the robot comes near,
// and then (the simulator's agent-timing variation) only after a delay.

#include <optional>

#include "ffi/sim/world.hpp"

namespace ffi::sim {

class AgentMotion {
 public:
  // `start_delay_s` (>= 0): the agent stands at its first waypoint this long after its start trigger.
  explicit AgentMotion(AgentSpec spec, double start_delay_s = 0.0);
  // Advances the agent to time t (s); `robot` is the robot's true position (for the start trigger).
  void update(double t, Vec2 robot);
  Vec2 position() const { return position_; }
  double heading() const { return heading_; }
  bool started() const { return start_time_.has_value(); }
  const AgentSpec& spec() const { return spec_; }

  // The pure function behind update(): position after walking for `elapsed` seconds since the start.
  Vec2 positionAfter(double elapsed, double* heading = nullptr) const;

 private:
  AgentSpec spec_;
  double start_delay_s_ = 0.0;
  std::optional<double> start_time_;  // when it starts walking (trigger + delay)
  Vec2 position_;
  double heading_ = 0.0;
};

}  // namespace ffi::sim
