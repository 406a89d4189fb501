#pragma once
// A differential-drive base: unicycle kinematics with speed and acceleration limits, command latency, a
// command watchdog and wheel-slip noise; wheel odometry with scale error, heading drift and noise.
// The true pose is for the simulator and evaluation only.

#include <deque>
#include <random>

#include "ffi/messages/odometry.hpp"
#include "ffi/messages/pose.hpp"
#include "ffi/sim/world.hpp"

namespace ffi::sim {

using Pose = msg::Pose2D;  // the simulator's poses are the robot's message type

class BaseSimulator {
 public:
  BaseSimulator(const RobotSpec& robot, const BaseSpec& base, Pose start, unsigned seed);

  void command(double t, double v, double omega);  // takes effect after the latency
  // Advances to time t + dt. `blocked(pose)` says whether the footprint at a pose collides: the base
  // then stays where it was and stops (a collision is counted).
  template <class Blocked>
  void step(double dt, Blocked&& blocked);

  const Pose& truePose() const { return pose_; }
  double trueSpeed() const { return v_; }
  double trueTurnRate() const { return omega_; }
  msg::Odometry odometry() const;
  double time() const { return t_; }
  int collisions() const { return collisions_; }
  double distanceTravelled() const { return travelled_; }

 private:
  struct TimedCommand {
    double t, v, omega;
  };
  void integrate(double dt, Pose& next);

  RobotSpec robot_;
  BaseSpec base_;
  std::mt19937 rng_;
  std::deque<TimedCommand> pending_;
  double target_v_ = 0.0, target_omega_ = 0.0, last_command_t_ = -1e9;
  double t_ = 0.0, v_ = 0.0, omega_ = 0.0, travelled_ = 0.0;
  Pose pose_, odom_;
  int collisions_ = 0;
  double last_blocked_t_ = -1e9;
};

template <class Blocked>
void BaseSimulator::step(double dt, Blocked&& blocked) {
  Pose next = pose_;
  integrate(dt, next);
  if (blocked(next)) {
    // Pushing against an obstacle is one collision until the robot has been free of it for a second.
    if (t_ - last_blocked_t_ > 1.0) ++collisions_;
    last_blocked_t_ = t_;
    v_ = 0.0;
    omega_ = 0.0;
  } else {
    pose_ = next;
  }
  t_ += dt;
}

}  // namespace ffi::sim
