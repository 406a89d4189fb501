#pragma once
// Damping the heading's limit cycle (not in the paper). The goal direction is a saturating function of
// the flow (45 deg x (p_left - p_right)): a heading error of 5 to 10 degrees already gives 30 to 45, and
// the candidates turn the robot at about goal / (horizon_s / 2). That is a loop gain of 4 to 6 per
// second; with the loop's latency (image capture to command: 0.2 to 0.4 s on a loaded computer or through
// ROS) the product nears the limit of stability (pi / 2 for an integrator with a delay), the robot
// overshoots, and the goal swings from one side to the other about once a second. In the office's 1.2 m
// walkway that swing put the robot against a desk (docs/ros.md).
//
// The damper watches the goal's sign: a reversal between goals of at least min_goal_deg either side
// counts; reversals_to_damp reversals within window_s cut the gain by cut_factor (not below min_gain; the
// count starts again). Each recover_s without a reversal raise it by 1 / cut_factor, up to 1. The planner
// gets gain x goal. A steady turn (a corner) never reverses, so it keeps the full gain; only a swing pays.
//
// With the proportional steering (heading_controller.hpp, the default since) the swing has not been seen;
// the damper acts on whichever goal the loop has.
//
// Pure: the robot clock and the goal in, the damped goal out.

#include <deque>

namespace ffi::repeat {

struct HeadingDamperConfig {
  bool enabled = false;          // opt-in until a CI run has it on (docs/telemetry.md)
  double min_goal_deg = 8.0;     // deg: smaller goals are noise, not a swing
  int reversals_to_damp = 3;     // this many reversals...
  double window_s = 2.0;         // s: ...within this long cut the gain
  double cut_factor = 0.6;       // the gain is multiplied by this at each cut
  double min_gain = 0.3;         // never below
  double recover_s = 3.0;        // s without a reversal before the gain grows back by 1 / cut_factor
};

class HeadingDamper {
 public:
  explicit HeadingDamper(HeadingDamperConfig config) : config_(config) {}
  // The goal to plan with at time t_s (robot clock, s) for the measured goal_deg.
  double update(double t_s, double goal_deg);
  double gain() const { return gain_; }

 private:
  HeadingDamperConfig config_;
  double gain_ = 1.0;
  int last_side_ = 0;                 // sign of the last goal beyond min_goal_deg
  std::deque<double> reversals_;      // times of recent reversals
  double calm_since_ = 0.0;           // last reversal or last change of the gain
  bool started_ = false;
};

}  // namespace ffi::repeat
