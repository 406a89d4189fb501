#pragma once
// What the robot does in one cycle of a detour (detour_planner.hpp says where the route is, which
// candidates its window and corridor allow, and on which side the detour goes once it has chosen).
//
// The lane: of the lines parallel to the route, lane_step_m apart within max_lateral_m of it, the one
// nearest to the route (on the detour's side once chosen) that is free for lane_clear_m ahead of the
// robot in the inflated grid and can be reached sideways from where the robot is. In front of the obstacle that is the first lane beside it; once past, the
// route itself. The goal direction points at the lane lane_aim_m ahead, or where the route is blocked if
// that is nearer (at least 0.3 m): the closer the obstacle, the steeper the way into the lane. Then, in order:
//   1. a moving candidate that is free, inside the corridor, within the window of the route's direction
//      and not across the route to the other side, scored against that goal;
//   2. none, and the robot still faces roughly along the route (within 45 deg): it stopped too close to go round
//      within the window; back off straight at slow_speed while the way behind is free, for
//      detour.backoff_step_m at a time (a back-off under way goes on before anything else is tried), at
//      most detour.max_backoff_m behind where the detour began;
//   3. turn on the spot at half the turn rate towards the lane's side, while the heading stays within the
//      window;
//   4. nothing: no motion (the safety rules stop the robot with `no_passage`). No free lane at all is
//      also nothing: the passage is too narrow.
// Turning and backing off check the robot's own place and the path behind in the grid (the LiDAR sees
// all round; with a forward-only LiDAR set max_backoff_m to 0).
//
// Pure: candidates, grid, plan and the current velocity in; the choice out.

#include <optional>

#include "ffi/repeat/detour_planner.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"

namespace ffi::repeat {

enum class DetourMotion { Candidate, TurnOnTheSpot, BackOff, None };
const char* toString(DetourMotion motion);

struct DetourChoice {
  DetourMotion motion = DetourMotion::None;
  CandidateChoice choice;  // best: what to command (empty with DetourMotion::None)
  int side = 0;            // the side this motion goes round on (+1 left, -1 right, 0 says nothing)
  std::optional<double> lane_m;  // the lane driven in (lateral offset from the route, left positive); none free: empty
  double goal_deg = 0.0;         // robot frame: towards the lane
};

inline constexpr double kLaneStepM = 0.1;  // lanes are this far apart

DetourChoice chooseDetourMotion(const std::vector<Candidate>& candidates, const ObstacleGrid& grid, const DetourPlanner& planner,
                                const DetourPlan& plan, double speed, const CandidateConfig& candidate_config,
                                const DetourConfig& detour_config, Velocity current);

}  // namespace ffi::repeat
