#pragma once
// Turning on the spot towards the goal (not in the paper; Nav2's DWB and its spin recovery do the
// same). The candidate sets all drive forward, so a robot that overshot a corner and stands near a wall
// with the goal direction to the wall's side finds every candidate towards the goal blocked, and would
// wait for ever (`no_candidate_towards_route`): the wall will not step aside. A round robot turning on
// the spot sweeps nothing new, so when no moving candidate is usable, the goal lies at least
// turn_in_place_min_goal_deg to one side, the robot is (nearly) stopped (at most one control period's
// acceleration: a rolling robot stops first) and touches nothing (its place may be inside the margin:
// turning there gets it no closer to anything), it
// brakes and turns towards the goal at turn_in_place_rate. A goal nearly straight ahead (a person in
// the way) never turns the robot: it stops and waits as before.
//
// Pure: the grid, the goal direction and the current velocity in, a candidate (or none) out.

#include <optional>

#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"

namespace ffi::repeat {

// The in-place turn towards `goal_direction_deg` (robot frame, left positive), or none (disabled, goal
// too near straight ahead, still rolling, or touching an obstacle). Its end direction is the heading it would
// reach after horizon_s, at most the goal.
std::optional<Candidate> turnTowardsGoal(const ObstacleGrid& grid, double goal_direction_deg, const CandidateConfig& config,
                                         Velocity current);

}  // namespace ffi::repeat
