#pragma once
// Backing out of a place the robot is stuck in (not in the paper; Nav2's BackUp recovery behaviour does
// the same). Under load (a few decisions per second) the robot can overshoot a corner and end up next to
// a desk or a wall with every forward candidate getting closer to it: turning on the spot
// (turn_in_place.hpp) does not help when the goal direction swings from one side to the other, and the
// robot turned back and forth for minutes in the office's walkway (docs/telemetry.md). Stepping back to
// where it came from gives the room to turn the corner again.
//
// Stuck: for stuck_after_s the robot has made no progress (odometry moved less than progress_m and turned
// less than progress_turn_deg net since the clock started: a taught turn on the spot is progress, turning
// back and forth is not) and all that time no moving candidate was usable and it was cornered: inside its
// margin, or with no free candidate at all. A person standing in the way at a distance leaves candidates
// free (only none towards the route), so the robot waits behind people as before; and a robot that waited
// a minute uncornered does not back off the moment it becomes cornered.
// Then it backs off straight at backoff_speed, the way behind checked in the LiDAR grid every cycle
// (never unless the scan's beams cover rear_fov_deg behind the robot and 90 % of those beams are valid,
// a hit beyond the footprint or no return: a forward-looking LiDAR, or one whose rear is masked or
// blocked by the robot itself, never backs off), until odometry has moved backoff_m, the way behind is
// no longer free, or twice the time that takes (plus 1 s) has passed; after that it drives at most at the
// slowest candidate speed for cautious_m, so it meets the corner slowly enough to turn. At most
// max_backoffs back-offs happen before the robot has got further than backoff_series_m from where the
// first began: in a dead end it waits instead of backing down the route.
// Paused, lost or detouring (the detour has its own back-off) suspends it and restarts the clock.
//
// Pure: odometry, the candidate situation and the grid in; whether to back off and a speed cap out.

#include <optional>

#include "ffi/messages/laser_scan.hpp"
#include "ffi/messages/pose.hpp"
#include "ffi/repeat/obstacle_grid.hpp"
#include "ffi/repeat/trajectory_candidates.hpp"

namespace ffi::repeat {

struct RecoveryConfig {
  bool enabled = true;               // back off when stuck (false: wait, as before)
  double stuck_after_s = 3.0;        // s: stuck this long before backing off
  double progress_m = 0.05;          // m of odometry travel that count as progress
  double progress_turn_deg = 20.0;   // deg of net turn that count as progress
  double backoff_m = 0.3;            // m backed off (odometry) before trying again
  double backoff_speed = 0.1;        // m/s backwards
  double cautious_m = 1.0;           // m after a back-off driven at most at the slowest candidate speed
  double rear_fov_deg = 90.0;        // deg: the scan must cover this wide a sector behind the robot
  int max_backoffs = 3;              // back-offs at most...
  double backoff_series_m = 1.0;     // ...before the robot is this far (m) from where the first began
};

struct RecoveryInputs {
  double t_s = 0.0;                     // robot clock
  std::optional<msg::Pose2D> odometry;  // none: no progress can be measured, never backs off
  bool moving_candidate = false;        // a usable moving candidate towards the goal this cycle
  bool cornered = false;                // inside the margin, or no free candidate at all
  bool way_back_free = false;           // backOffCandidate found the way behind free
  bool suspended = false;               // paused, lost or detouring
};

struct RecoveryPlan {
  bool backing_off = false;             // command the back-off candidate this cycle
  bool started = false, ended = false;  // this cycle
  double stuck_s = 0.0;                 // how long it had been stuck when it started
  double backed_off_m = 0.0;            // how far the back-off went when it ended
};

class StuckRecovery {
 public:
  explicit StuckRecovery(RecoveryConfig config) : config_(config) {}
  RecoveryPlan update(const RecoveryInputs& in);
  bool backingOff() const { return backoff_from_.has_value(); }
  // After a back-off, until the robot has moved cautious_m: cap the wanted speed at the slowest set.
  bool cautious() const { return cautious_from_.has_value(); }
  // Where caution ends: called with the newest odometry before the speed is chosen.
  void updateCaution(const std::optional<msg::Pose2D>& odometry);

 private:
  RecoveryConfig config_;
  std::optional<msg::Pose2D> anchor_;  // pose at the last progress
  double anchor_t_ = 0.0;
  std::optional<msg::Pose2D> backoff_from_;
  double backoff_t_ = 0.0;                  // when the back-off under way began
  std::optional<msg::Pose2D> cautious_from_;
  std::optional<msg::Pose2D> series_from_;  // where the first back-off of this series began
  int series_backoffs_ = 0;
};

// The back-off: straight back at backoff_speed (braked towards it within the acceleration limits), its
// path checked over backoff_m plus 0.1 m plus the braking distance: each point outside the margin, or
// further from everything than the point before it (a robot inside its margin, even touching, may back
// away; Nav2's BackUp checks only the path too). None when the way behind is not free or the scan does
// not see behind the robot (scanSeesBehind).
std::optional<Candidate> backOffCandidate(const ObstacleGrid& grid, const msg::LaserScan& scan, const RecoveryConfig& config,
                                          const CandidateConfig& candidates, Velocity current);

// Whether the scan's beams cover the sector of `width_deg` centred straight behind the sensor, and at
// least 90 % of the beams in it are valid: a hit beyond `self_radius_m` (nearer is the robot's own body,
// which hides what is behind it) or no return within range (REP-117; NaN, -inf and too-close readings
// are not).
bool scanSeesBehind(const msg::LaserScan& scan, double width_deg, double self_radius_m);

}  // namespace ffi::repeat
