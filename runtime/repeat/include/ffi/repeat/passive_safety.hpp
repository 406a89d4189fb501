#pragma once
// Passive safety near people (not in the paper; the speed-and-separation monitoring of ISO/TS 15066,
// applied to a mobile base): near someone who has been seen walking (a dynamic track,
// moving_obstacles.hpp: moved repeat.moving.dynamic_after_m since first seen, moving or standing now)
// the robot keeps a speed v from which it is at rest before they could reach it, were they to walk
// straight at it now:
//   v_p (T_r + v / a) + c (v T_r + v^2 / (2 a)) + C <= d
// d    clearance between the footprint and the person's near face now (m; distance to the centre of
//      their seen points - how far that centre lies beyond their near face - the robot's radius; with
//      their seen radius instead, d came out 0.2 m short: the arc's centre lies short of theirs and
//      its farthest point is beside it);
// v_p  the fastest they have been tracked at, at least min_person_speed (m/s);
// T_r  reaction_s: from their first step to the robot braking (the tracker needs min_observations scans
//      to see the motion, the loop one more cycle);
// a    the braking deceleration (repeat.candidates.max_accel);
// c    cos of their bearing from the heading. Only someone ahead (c > 0) limits the speed: beside or
//      behind, driving on takes the robot away from or past them, and standing would not keep them off;
// C    the safety margin (repeat.grid.safety_margin_m).
// The largest such v is the positive root of the quadratic; none (d too small already): 0.
//
// Creeping (creep, on by default): where that root is below the slowest candidate set (repeat.candidates
// .slow_speed, v_s), the robot may still pass at v_s if it is at rest before they could reach it
// without the margin: v_p (T_r + v_s / a) + c (v_s T_r + v_s^2 / (2 a)) <= d. The margin is what is
// given up at creep speed, never the stopping distance; otherwise the limit stands and the supervisor
// stops (person_near). Without creeping, the two office soak runs tried (seeds 101, 102) timed out at
// 200 s: the robot stood before the colleague, who walks to and fro across the corridor with 2 s
// pauses, because at either end of their walk the root was below the slowest set.
//
// Why: with the moving people predicted (moving_obstacles.hpp), the office soak's 3 collisions in 17
// runs were each a colleague who had paused at the corridor's edge and stepped out about 0.75 m in
// front of the robot at 0.5 m/s: seeing the motion took 0.25 s, braking 0.6 s, and the robot was still
// rolling at 0.07 to 0.18 m/s when they met it. Passing a standing person slowly is what lets a robot stop in time.

#include <optional>
#include <vector>

#include "ffi/repeat/moving_obstacles.hpp"

namespace ffi::repeat {

struct PassiveSafetyConfig {
  bool enabled = true;
  bool creep = true;              // at the slowest candidate set without the margin, where the robot still stops before they reach it
  double reaction_s = 0.4;        // s, T_r
  double min_person_speed = 0.5;  // m/s, v_p at least this (someone tracked only slowly may still walk)
};

struct PassiveSafetyInputs {
  double robot_radius_m = 0.3;
  double margin_m = 0.1;  // C
  double decel = 0.8;     // m/s^2, a
  double creep_speed = 0.15;  // m/s, v_s: the slowest candidate set (repeat.candidates.slow_speed)
};

// The speed limit (m/s) near the given dynamic objects (robot frame), however far; none: no dynamic object ahead, or off. Pure.
std::optional<double> passiveSafetySpeed(const std::vector<MovingObstacle>& people, const PassiveSafetyInputs& robot, const PassiveSafetyConfig& config);

}  // namespace ffi::repeat
