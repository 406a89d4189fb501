#pragma once
// Getting out of a moving obstacle's way (not in the paper). When no candidate is usable and the robot
// braking where it is would be met by a moving obstacle (a person crossing the robot's path while it is
// in the crossing, or walking at it while it stands), stopping is the worse choice: among the candidates
// the grid leaves free, no faster than `max_speed` (the loop's wanted speed, under the safety caps), and
// that end within max_deviation_deg of ahead, take the one whose first
// conflict with the predicted obstacles comes latest (none: best), if that is at least margin_s later
// than braking's; ties go to the faster candidate, which leaves the crossing sooner. Otherwise: none
// (the robot stops as before).

#include <limits>
#include <optional>
#include <vector>

#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"

namespace ffi::repeat {

struct EvasionChoice {
  std::optional<Candidate> best;
  std::optional<double> braking_conflict_s;  // when braking here would be met (none: it would not)
  std::optional<double> chosen_conflict_s;   // when the chosen candidate would be (none: never within the prediction)
};

// The path of braking from `current` to a stand still under the acceleration limits, sampled every
// step_s (from step_s on), standing until `until_s`.
std::vector<std::array<double, 2>> brakingPath(Velocity current, const CandidateConfig& config, double until_s);

EvasionChoice evadeMoving(const std::vector<Candidate>& candidates, const ObstacleGrid& grid, Velocity current, const CandidateConfig& config,
                          double max_speed = std::numeric_limits<double>::infinity(), double max_deviation_deg = 90.0,
                          double margin_s = 0.3);

}  // namespace ffi::repeat
