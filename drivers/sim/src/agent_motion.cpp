#include "ffi/sim/agent_motion.hpp"

#include <algorithm>
#include <cmath>

#include "ffi/sim/geometry.hpp"

namespace ffi::sim {

AgentMotion::AgentMotion(AgentSpec spec, double start_delay_s)
    : spec_(std::move(spec)), start_delay_s_(std::max(0.0, start_delay_s)), position_(spec_.waypoints.front()) {}

Vec2 AgentMotion::positionAfter(double elapsed, double* heading) const {
  const auto& w = spec_.waypoints;
  if (w.size() < 2 || spec_.speed <= 0.0) return w.front();
  // Legs: waypoint k -> k+1 (and last -> first when looping), each followed by a pause.
  const std::size_t legs = spec_.loop ? w.size() : w.size() - 1;
  double cycle = 0.0;
  for (std::size_t k = 0; k < legs; ++k) cycle += norm(w[(k + 1) % w.size()] - w[k]) / spec_.speed + spec_.pause_s;
  double t = elapsed;
  if (spec_.loop && cycle > 0.0) t = std::fmod(t, cycle);
  for (std::size_t k = 0; k < legs; ++k) {
    const Vec2 a = w[k], b = w[(k + 1) % w.size()];
    const double len = norm(b - a);
    const double walk = len / spec_.speed;
    if (heading && len > 0) *heading = std::atan2(b.y - a.y, b.x - a.x);
    if (t < walk) return a + (t / walk) * (b - a);
    t -= walk;
    if (t < spec_.pause_s) return b;
    t -= spec_.pause_s;
  }
  return spec_.loop ? w.front() : w.back();
}

void AgentMotion::update(double t, Vec2 robot) {
  if (!start_time_) {
    const bool near = spec_.start_when_robot_within <= 0.0 || norm(robot - spec_.waypoints.front()) <= spec_.start_when_robot_within;
    if (near) start_time_ = t + start_delay_s_;
  }
  if (start_time_ && t >= *start_time_) position_ = positionAfter(t - *start_time_, &heading_);
}

}  // namespace ffi::sim
