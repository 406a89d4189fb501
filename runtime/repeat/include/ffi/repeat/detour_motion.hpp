#pragma once
// What the robot does in one cycle of a detour (detour_planner.hpp says where the route is, which
// candidates its window and corridor allow, and on which side the detour goes once it has chosen). In
// order:
//   1. a moving candidate that is free, inside the corridor, within the window of the route's direction
//      and not across the route to the other side, scored against the detour's goal;
//   2. none, and the robot still faces along the route (within 30 degrees): back off straight at
//      slow_speed while the way behind is free, at most detour.max_backoff_m behind where the detour
//      began (it stopped too close to go round within the window);
//   3. turn on the spot at half the turn rate, towards the detour's side (or, before one is chosen, the
//      free way nearest the goal), while the heading stays within the window;
//   4. back off as in 2 whatever the heading;
//   5. nothing: no motion (the safety rules stop the robot with `no_passage`).
// Turning and backing off check the robot's own place and the path behind in the grid (the LiDAR sees
// all round; with a forward-only LiDAR set max_backoff_m to 0).
//
// Pure: candidates, grid, plan and the current velocity in; the choice out.

#include "ffi/repeat/detour_planner.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"

namespace ffi::repeat {

enum class DetourMotion { Candidate, TurnOnTheSpot, BackOff, None };
const char* toString(DetourMotion motion);

struct DetourChoice {
  DetourMotion motion = DetourMotion::None;
  CandidateChoice choice;  // best: what to command (empty with DetourMotion::None)
  int side = 0;            // the side this motion goes round on (+1 left, -1 right, 0 says nothing)
};

DetourChoice chooseDetourMotion(const std::vector<Candidate>& candidates, const ObstacleGrid& grid, const DetourPlanner& planner,
                                const DetourPlan& plan, double speed, const CandidateConfig& candidate_config,
                                const DetourConfig& detour_config, Velocity current);

}  // namespace ffi::repeat
