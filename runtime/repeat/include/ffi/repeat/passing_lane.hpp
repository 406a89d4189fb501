#pragma once
// Passing a standing obstacle beside the route (not in the paper; Nav2's path followers do the same with
// a path offset). Without it the robot follows the taught line until the candidates that keep to it are
// blocked, which, at the 2 s horizon and the slow speed near a person, is 0.2 to 0.5 m before the
// obstacle: too late to step aside within max_goal_deviation_deg of a goal that pulls back to the route.
// In a generated 2.4 m corridor with a person standing 0.65 m beside the path (a gap of 1.5 m for a
// 0.6 m robot), the robot then waited 0.15 m from them in 3 of 4 seeds (docs/benchmarks.md, session 37).
//
// Each cycle the taught path ahead (the map's odometry poses from the tracker's place on, lookahead_m of
// it) is laid in the robot's odometry frame: the robot taken to be on it at the tracked place, its
// heading the taught one less the steering's measured heading error (vision; ground truth is never
// used). Lanes parallel to it at offsets o (left positive) are checked in the inflated grid (robot
// radius + safety margin), a point every grid cell along the path:
//   blocked ahead:  the lane o = 0 (the taught path) meets an inflated cell within lookahead_m;
//   a lane:         o1, the smallest |o| <= max_offset_m, in steps of offset_step_m, free over the whole
//                   look-ahead (on a tie, the left), moved clearance_m further out where the lanes
//                   beyond it are free: |o| = min(|o1| + clearance_m, (|o1| + |o2|) / 2), o2 the last
//                   free lane on from o1 within max_offset_m (o1 alone passes a person with the safety
//                   margin and no more: 0.17 m in the corridor above);
//   start:          blocked ahead, a lane found, tracking confident and nothing in the grid moving, on
//                   every cycle for confirm_s (a person still walking is the moving-obstacle tracker's
//                   and passive safety's; one who stands is an obstacle to pass). Without the wait, 21
//                   of 24 passes in the generated worlds began with the path blocked at the far end of
//                   the look-ahead, as someone walked into it before the tracker called them moving,
//                   and in 2 of the 6 indoor runs with people the pass went to the side the person was
//                   heading for and the robot waited there until its time limit (docs/benchmarks.md,
//                   session 38).
// While a pass is under way the path stays where it was laid (odometry over a few metres drifts by
// centimetres; a path re-laid from the robot's own place each cycle would move with it) and the goal is
// pure pursuit of the lane: the direction to the point aim_m ahead of the robot's projection, o to the
// side. The lane is chosen again every cycle on the side first chosen (no dithering between sides);
// with the taught path free ahead of the robot's projection and the robot past the furthest point where
// the pass saw it blocked (hysteresis: a path that reads free for one scan at the inflation's edge does
// not end the pass beside the obstacle), the lane is o = 0 (back onto the route); back within
// done_lateral_m of it, the pass is over and the images steer again. The projection is sought within
// 1 m of the last one, ahead also as far as the odometry moved since (a route that comes back past
// itself is not projected onto its other leg); the aim point beyond the path's end lies on along its
// last edge. A pass also ends after max_distance_m along
// the path or at the path's end (a segment's end: another odometry frame; then no pass is laid again for
// lookahead_m of travel, so offsets do not add up pass after pass), with tracking lost, stale odometry,
// or when a detour or a back-off takes over. No free lane: the pass keeps its last lane and the
// candidates, which alone decide what is free, stop the robot; after give_up_s without a free lane on its
// side the pass ends (the images steer, and a new pass, laid from where the robot is, may take the other
// side).
//
// Left as they are: lane points jump across the outside of a taught corner (offset x turn angle; the
// candidates check what is driven there), and the path is laid from one frame's heading error (1 degree
// is 5 cm at 3 m). Only the goal and a speed cap change: the grid, the candidates, passive safety and the
// supervisor are the same.
//
// Opt-in (passing.enabled: false by default). Found by the clean-clone CI of session 38: with the machine
// loaded (7.6 to 9.3 decisions/s, half the frames dropped) the office robot overshot the walkway's
// corner, found the taught path within the desks' inflation 0.9 m ahead in the static world, and a pass
// took the corner by odometry from a path laid mid-turn: the run ended 0.35 to 0.39 m from the end
// instead of 0.05. Passes should not start where the taught route turns within the look-ahead; until
// that is built and measured, the robot waits beside such obstacles as before unless this is turned on.
//
// Pure: the taught poses, odometry and the grid in; the goal out.

#include <array>
#include <optional>
#include <vector>

#include "ffi/messages/pose.hpp"
#include "ffi/repeat/keyframe_source.hpp"
#include "ffi/repeat/obstacle_grid.hpp"

namespace ffi::repeat {

struct PassingConfig {
  bool enabled = false;         // opt-in: see below (a pass begun at a corner under load)
  double lookahead_m = 3.0;     // m: the taught path checked this far ahead
  double max_offset_m = 0.5;    // m: lanes at most this far to a side of the taught path
  double offset_step_m = 0.05;  // m: lanes tried every this much
  double clearance_m = 0.2;     // m: the lane this much further out than the nearest free one (at most the free lanes' middle)
  double aim_m = 1.5;           // m: the goal points at the lane this far ahead
  double done_lateral_m = 0.1;  // m: back within this of the taught path, with it free ahead: over
  double confirm_s = 1.0;       // s: blocked with a lane free and nothing moving this long before a pass starts
  double give_up_s = 2.0;       // s: no free lane on the side chosen this long: the pass ends
  double max_speed = 0.3;       // m/s while passing
  double max_distance_m = 8.0;  // m along the path: a pass that long ends (the images steer again)
};

// The taught path in the robot's odometry frame, a vertex per keyframe, with its along-path distance.
struct PathVertex {
  double x = 0.0, y = 0.0, along_m = 0.0;
};
using TaughtPath = std::vector<PathVertex>;

// The taught path from fractional along-route position `position` (keyframes, as
// TrackingResult::cell_position) on, at least `length_m` of it where the segment has it (another
// segment is another odometry frame: it stops there), laid in the odometry frame of `odometry`: the
// robot is taken to be at the taught pose at `position`, turned `heading_error_rad` to the right of it
// (the heading controller's error: positive when the route lies to the robot's left). Keyframes of a turn
// on the spot (no distance) add no vertex.
TaughtPath taughtPathInOdometry(const KeyframeSource& route, double position, double heading_error_rad, const msg::Pose2D& odometry,
                                double length_m);

// Where a pose lies against the path: the along-path distance of its projection and its offset (left of
// the path positive). A path of fewer than two vertices: along 0, lateral the distance to its vertex.
struct PathPlace {
  double along_m = 0.0;
  double lateral_m = 0.0;
};
PathPlace placeOnPath(const TaughtPath& path, const msg::Pose2D& pose);
// The same over the path's edges that reach into [from_m, to_m] only (along-path distances).
PathPlace placeOnPath(const TaughtPath& path, const msg::Pose2D& pose, double from_m, double to_m);

// The point `offset_m` to the left of the path at along-path distance `along_m` (before the start: the
// start; beyond the end: on along the last edge's direction), in the path's (odometry) frame.
std::array<double, 2> pathPoint(const TaughtPath& path, double along_m, double offset_m);

// The first along-path distance in [from_m, to_m] where the lane at `offset_m` meets an inflated cell of
// `grid` (the robot frame at odometry pose `robot`), sampled every `step_m`; none: free.
std::optional<double> laneBlockedAt(const ObstacleGrid& grid, const TaughtPath& path, const msg::Pose2D& robot, double from_m, double to_m,
                                    double offset_m, double step_m);

// The nearest free lane in [from_m, to_m]: offsets 0, step, 2 step, ... up to max_offset_m, to the left
// and the right (side +1 or -1: that side only, 0 included); left first on a tie. None: no lane.
std::optional<double> nearestFreeLane(const ObstacleGrid& grid, const TaughtPath& path, const msg::Pose2D& robot, double from_m, double to_m,
                                      const PassingConfig& config, int side);

// The lane to pass in (see above): nearestFreeLane moved clearance_m further out where the lanes beyond
// it are free. 0: the path itself is free; none: no lane.
std::optional<double> passingLane(const ObstacleGrid& grid, const TaughtPath& path, const msg::Pose2D& robot, double from_m, double to_m,
                                  const PassingConfig& config, int side);

struct PassingInputs {
  double t_s = 0.0;                      // robot clock
  std::optional<msg::Pose2D> odometry;   // the newest odometry pose; none: no pass (one under way ends)
  std::optional<TaughtPath> fresh_path;  // the taught path laid this cycle (none: no confident place and heading)
  bool may_start = false;                // tracking confident, nothing moving in the grid, no detour or back-off
  bool suspend = false;                  // tracking lost, a detour or a back-off: a pass under way ends
};

struct PassingPlan {
  bool active = false;            // steer by goal_deg this cycle
  bool started = false, ended = false;
  double goal_deg = 0.0;          // robot frame, left positive
  double lane_m = 0.0;            // the lane driven for (0: back onto the taught path)
  double lateral_m = 0.0;         // where the robot is, left of the taught path positive
  std::optional<double> blocked_ahead_m;  // the taught path blocked this far ahead of the robot's projection
};

class PassingPlanner {
 public:
  explicit PassingPlanner(PassingConfig config = {}) : config_(config) {}
  PassingPlan update(const PassingInputs& in, const ObstacleGrid& grid);
  bool active() const { return path_.has_value(); }

 private:
  PassingConfig config_;
  std::optional<TaughtPath> path_;  // laid when the pass began
  double start_along_m_ = 0.0;
  double last_along_m_ = 0.0;       // the robot's projection last cycle
  std::optional<msg::Pose2D> last_pose_;  // ... and its odometry then
  double blocked_until_m_ = 0.0;    // the furthest along the path it was seen blocked during this pass
  std::optional<double> blocked_since_;  // the start's conditions held on every cycle since
  std::optional<double> no_lane_since_;  // a pass under way without a free lane on its side since
  std::optional<msg::Pose2D> restart_from_;  // a pass ended by max_distance_m or the path's end here: none before lookahead_m on
  double lane_m_ = 0.0;
  int side_ = 0;
};

}  // namespace ffi::repeat
