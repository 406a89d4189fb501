#pragma once
// Trajectory candidates (DESIGN.md section 8, step 6): a fixed set of target (v, omega) commands, each
// with the points the robot sweeps over a short horizon in the robot frame when it accelerates from its
// current (v, omega) towards the target under the acceleration limits (section 8.6). What a chosen
// candidate commands this cycle is one control period's step towards its target, so every command is
// reachable from the current velocity within one cycle, and the collision check covers the path the
// robot really drives (a robot turning left keeps turning left for a moment). Candidates
// whose points fall on inflated obstacle cells, or meet a moving obstacle's predicted position at the
// time the robot would be there (ObstacleGrid::predicted, moving_obstacles.hpp), are removed (a robot already inside its margin keeps the
// slowest set's candidates that never get closer to anything than it is: ObstacleGrid::escapes); the rest are scored against the goal
// direction with the paper's S = 1 - sqrt(sqrt(0.005 * theta_a)), theta_a = |theta_g - theta_p| in
// degrees (theta_p: direction of the candidate's end point). No free candidate: stop.

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "ffi/messages/velocity.hpp"
#include "ffi/repeat/obstacle_grid.hpp"

namespace ffi::repeat {

struct CandidateConfig {
  double speed = 0.4;            // m/s of the fast set (fixed sets, from speed down to slow_speed)
  // Following the teach: the wanted speed's fast end is the taught speed at the tracked keyframe (map
  // odometry over capture times) times taught_speed_gain, at most max_speed (the robot's max_speed caps
  // it), and the candidates get a set at the wanted speed itself above the fixed sets below it.
  // On by default since the lost tracker's search is bounded by its uncertainty (keyframe_tracker.hpp):
  // the 13-keyframe jump that made the campus leg arrive 3.0 m early happened with it off as well.
  bool follow_taught_speed = true;
  double taught_speed_gain = 1.0;
  double max_speed = 1.0;        // m/s
  double slow_speed = 0.1;       // m/s of the slow set; sets in between are spread evenly
  // The confidence that sets the wanted speed between slow_speed and the fast speed (guidance.hpp):
  // min(1, p(straight) / full_speed_p_straight). 1: v = slow + (fast - slow) p(straight) (until
  // 2026-12-24); the default exp(-1/2), p(straight) of flows one sigma_px off centre: within a flow's
  // sigma the robot is on course and drives at the fast speed. On the winter repeat p(straight) on
  // straights had a median of 0.88 with flows no larger than summer's steering allows, and the linear
  // law kept the robot at 0.41 m/s on straights taught at 0.5 (docs/telemetry.md, 2026-12-24).
  double full_speed_p_straight = 0.6065306597126334;
  int speed_levels = 3;          // number of speed sets from speed down to slow_speed
  double max_turn_rate = 0.8;    // rad/s
  int turn_samples = 21;         // omega values from -max to +max
  double horizon_s = 2.0;        // how far ahead a candidate is checked (time)...
  double min_lookahead_m = 0.0;  // ...and at least this far along its path (slow candidates; turns up to 90 deg); 0: off
  double step_s = 0.1;           // sampling of the swept points
  double min_turn_radius_m = 0.0;  // candidates turning tighter are not generated (0: any)
  double corner_lookahead_m = 0.8; // the taught route turning by more than corner_turn_deg within this
  double corner_turn_deg = 25.0;   // distance ahead: drive at slow_speed
  // > 0: instead of slow_speed over the whole look-ahead, a braking profile towards the corner (or the
  // route's end) at distance d: sqrt(slow_speed^2 + 2 corner_decel d) (guidance.hpp). Without the
  // feed-forward it made the office robot overshoot a corner into the walkway's desks and stall; with
  // the proportional steering and the curvature feed-forward it is the default, and the office repeat
  // takes 1.13 times the teach instead of 1.50 (0 crawled at slow_speed over 0.8 m before every corner
  // and the end: 40 of 97 s; docs/telemetry.md).
  double corner_decel = 0.3;       // m/s^2; 0: slow_speed over the whole look-ahead (the paper)
  // A free candidate ending more than this far from the goal direction is not taken: a detour that
  // turns the camera away from the route loses the keyframes, so the robot waits for the way to clear.
  double max_goal_deviation_deg = 25.0;
  // No moving candidate towards the goal and the goal at least turn_in_place_min_goal_deg to one side:
  // turn on the spot towards it (turn_in_place.hpp).
  bool turn_in_place = true;
  bool compensate_latency = true;  // the goal less the turn made since the image was captured (guidance.hpp; with steering.proportional off)
  // The goal plus the taught route's own turn within turn_feedforward_lookahead_m after the tracked
  // keyframe (guidance.hpp): a corner taught as a turn on the spot is turned at once, not one
  // keyframe's flow at a time. On by default with the proportional steering (heading_controller.hpp),
  // whose gentler gain alone turned too late in the office's corners (docs/telemetry.md). Earlier, with
  // the movement probability's goal and corner_decel = 0.3, the campus leg with the person drove 3.16 m
  // past the end in one CI run with the tracker 13 keyframes behind.
  bool turn_feedforward = true;
  double turn_feedforward_lookahead_m = 0.3;
  double turn_in_place_min_goal_deg = 5.0;
  double turn_in_place_rate = 0.4;  // rad/s
  // Keeping clear (not in the paper; DWB's obstacle critics): a free candidate whose swept points come
  // within clearance_ref_m of anything (beyond the robot's radius) loses clearance_weight x (1 - its
  // clearance / clearance_ref_m) of its score, so the robot keeps to the middle of a narrow passage
  // instead of drifting against one side until nothing forward is free. 0: the paper's score alone.
  double clearance_weight = 0.0;
  double clearance_ref_m = 0.3;
  double max_accel = 0.8;          // m/s^2, the robot's (the driver's robot geometry overrides it)
  double max_turn_accel = 3.0;     // rad/s^2
  double control_period_s = 0.0667;  // one control cycle: how far a command may move per cycle
};

using msg::Velocity;  // m/s, rad/s

struct Candidate {
  double v = 0.0, omega = 0.0;                 // target
  Velocity command;                            // this cycle's command: one period towards the target
  std::vector<std::array<double, 2>> points;  // swept positions (robot frame), one per step_s from step_s on
  double step_s = 0.1;                         // time between swept positions
  double end_direction_deg = 0.0;              // theta_p
};

struct CandidateChoice {
  std::optional<Candidate> best;  // empty: no usable candidate
  double score = 0.0;
  int free = 0, total = 0;
  int usable = 0;  // free and within max_goal_deviation_deg of the goal direction
};

// `current`: the velocity the base is at (the last command; zero after a stop). `top_speed`: a set at
// this speed, above the fixed sets no faster than it (following the teach); empty: the fixed sets only.
std::vector<Candidate> sampleCandidates(const CandidateConfig& config, Velocity current = {}, std::optional<double> top_speed = std::nullopt);
// `current` moved towards `target` by at most accel * dt.
Velocity accelerationLimited(Velocity current, Velocity target, double max_accel, double max_turn_accel, double dt);
double candidateScore(double goal_direction_deg, double end_direction_deg);  // the paper's S
// The best free candidate at `speed` (m/s) within `max_deviation_deg` of the goal direction, falling back
// to slower sets when every such candidate at that speed is blocked.
// `allowed` (optional) removes candidates for other reasons (a detour's corridor); they count as not usable.
// `clearance`: the keeping-clear term (CandidateConfig::clearance_weight, clearance_ref_m); none: off.
struct ClearanceTerm {
  double weight = 0.0;
  double ref_m = 0.3;
};
CandidateChoice chooseCandidate(const std::vector<Candidate>& candidates, const ObstacleGrid& grid, double goal_direction_deg,
                                double speed, double max_deviation_deg = 180.0,
                                const std::function<bool(const Candidate&)>& allowed = {}, ClearanceTerm clearance = {});
// The smallest clearance (m beyond the robot's radius) of a candidate's swept points (not the robot's
// place now); +inf with nothing near.
double candidateClearance(const Candidate& candidate, const ObstacleGrid& grid);

}  // namespace ffi::repeat
