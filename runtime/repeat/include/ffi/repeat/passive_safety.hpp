#pragma once
// Passive safety near people (not in the paper; the speed-and-separation monitoring of ISO/TS 15066,
// applied to a mobile base): near someone who has been seen walking (a dynamic track,
// moving_obstacles.hpp: moved repeat.moving.dynamic_after_m since first seen, moving or standing now)
// the robot keeps a speed v from which it is at rest before they could reach it, were they to walk
// straight at it now:
//   v_p (T_r + v / a) + c (v T_r + v^2 / (2 a)) + C <= d
// d    clearance between the footprint and the person's edge now (m; centre distance - their radius -
//      the robot's radius);
// v_p  the fastest they have been tracked at, at least min_person_speed (m/s);
// T_r  reaction_s: from their first step to the robot braking (the tracker needs min_observations scans
//      to see the motion, the loop one more cycle);
// a    the braking deceleration (repeat.candidates.max_accel);
// c    max(0, cos of their bearing from the heading): what lies beside or behind is not driven into;
// C    the safety margin (repeat.grid.safety_margin_m).
// The largest such v is the positive root of the quadratic; none (d too small already): 0.
//
// Why: with the moving people predicted (moving_obstacles.hpp), the office soak's 3 collisions in 17
// runs were each a colleague who had paused at the corridor's edge and stepped out about 0.75 m in
// front of the robot at 0.5 m/s: seeing the motion took 0.25 s, braking 0.6 s, and the robot was still
// rolling at 0.03 to 0.08 m/s when they met it. Passing a standing person slowly is what lets a robot stop in time.
// Off by default (finding, docs/benchmarks.md "Soak"): switched on, the first two office soak runs timed
// out at 200 s, the robot waiting (person_near, then blocked) where the colleague walks to and fro
// across the corridor through it; the simulator's people do not give way to a waiting robot.

#include <optional>
#include <vector>

#include "ffi/repeat/moving_obstacles.hpp"

namespace ffi::repeat {

struct PassiveSafetyConfig {
  bool enabled = false;  // off by default: in the office soak it stopped the robot where the colleague walks to and fro (2 of 2 runs timed out)
  double reaction_s = 0.4;        // s, T_r
  double min_person_speed = 0.5;  // m/s, v_p at least this (someone tracked only slowly may still walk)
};

struct PassiveSafetyInputs {
  double robot_radius_m = 0.3;
  double margin_m = 0.1;  // C
  double decel = 0.8;     // m/s^2, a
};

// The speed limit (m/s) near the given dynamic objects (robot frame), however far; none: no dynamic object, or off. Pure.
std::optional<double> passiveSafetySpeed(const std::vector<MovingObstacle>& people, const PassiveSafetyInputs& robot, const PassiveSafetyConfig& config);

}  // namespace ffi::repeat
