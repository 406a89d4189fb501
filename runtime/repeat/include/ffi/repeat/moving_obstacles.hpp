#pragma once
// Moving obstacles (not in the paper; the dynamic-obstacle layer of Nav2's and DWA-style planners): the
// scan is cut into segments of neighbouring beams (range steps of at most segment_gap_m; one missing
// beam is bridged), and a segment is an object when it stands in front of what is beside it: the
// first valid beam outside it on either side is no return or farther by more than segment_gap_m, and
// it is at most max_object_radius_m from its centre to its farthest point (a person, a cart; walls and
// hedges are wider). A segment cut off by something nearer (occluded) or running on into the
// background (a wall's visible stretch) changes its extent as the robot moves, and its centre would
// slide with the robot: in the static office, clustering the grid's points made 30 % of the cycles see a
// "moving" obstacle. Each object is followed from scan to scan in the odometry frame, and its velocity
// is the least-squares slope of its positions over the last velocity_window_s. A track that has been seen min_observations times and moves faster than
// min_speed is predicted at constant velocity, and a candidate is in conflict with it where one of its
// swept points, at the time the robot would be there, comes within
//   clearance = robot radius + safety margin + the object's radius + prediction_margin_m
// of the object's predicted centre, for t up to predict_s. Inside that clearance already (someone next
// to the robot), a point conflicts only when it comes closer to the object than the robot is now, so
// that the robot may still move away.
//
// Why: the soak (docs/benchmarks.md) found every remaining collision to be a person crossing at about
// 0.8 m/s meeting the robot while it braked from 0.25 to 0.51 m/s: the grid saw them only where they
// were, and the stop came 0 to 0.4 s before contact, when braking takes 0.6 s. With their motion
// predicted the robot waits for them to pass (a slower candidate reaches the crossing later) or clears
// the crossing before they come (evasion: RepeatLoop::plan).
//
// Ground truth is never used: positions are the LiDAR's, the frame is the wheel odometry's.

#include <array>
#include <deque>
#include <optional>
#include <vector>

#include "ffi/messages/laser_scan.hpp"
#include "ffi/messages/pose.hpp"

namespace ffi::repeat {

struct MovingObstacleConfig {
  bool enabled = true;
  double segment_gap_m = 0.2;        // neighbouring beams this close in range belong to one object
  double max_object_radius_m = 0.8;  // objects wider (centre to farthest point) are background: walls, hedges
  double gate_m = 0.3;               // an object within this (plus max_speed x the time since) of a track's prediction continues it
  double max_speed = 3.0;            // m/s: faster apparent motion is not an object's (a wrong association)
  double min_speed = 0.3;            // m/s: slower tracks are standing; the grid holds them where they are
  double velocity_window_s = 0.5;    // velocity from the positions of the last this long
  int min_observations = 4;          // scans before a track's velocity is used
  double forget_after_s = 0.5;       // a track not seen this long is dropped
  double predict_s = 2.0;            // predicted at most this far ahead
  double prediction_margin_m = 0.1;  // added to the clearance (the centre of a seen arc lies short of the object's)
  double dynamic_after_m = 0.5;      // a track that has moved this far from where it was first seen is dynamic, also when it stands (passive_safety.hpp)
  double dynamic_memory_s = 5.0;     // ...until it has stood still this long (someone who stays put)
};

// A moving object as the planner sees it: in the robot frame of the pose given to moving(), at that time.
struct MovingObstacle {
  int id = 0;
  double x = 0.0, y = 0.0;    // m, centre of its points
  double vx = 0.0, vy = 0.0;  // m/s, over the ground, in the same frame
  double radius_m = 0.0;      // centre to its farthest point
  double near_m = 0.0;        // centre to its near face as last seen (<= radius_m): the gap to it is |centre| - near_m
  int observations = 0;
  double peak_speed = 0.0;    // m/s, the fastest it has been tracked at (once seen min_observations times)
};

// An object found in one scan (robot frame): the centre of its points, the farthest from it, and how far
// the centre lies beyond the object's nearest point from the sensor (a person's seen arc, beams evenly
// spaced in bearing: its centre lies about pi r / 4 short of theirs, their near face r (1 - pi / 4) short of it).
struct ScanObject {
  double x = 0.0, y = 0.0, radius_m = 0.0;
  double near_m = 0.0;
  int beams = 0;
};
// Where the LiDAR sits and what of the scan counts (the obstacle grid's values).
struct ScanMount {
  double x_m = 0.0, y_m = 0.0;        // sensor position in the robot frame
  double self_filter_radius_m = 0.0;  // hits this close to the robot's centre are its own parts
  double max_range_m = 6.0;           // objects whose nearest point is farther are left out
};
// The scan's foreground objects as described above. Pure.
std::vector<ScanObject> foregroundObjects(const msg::LaserScan& scan, const ScanMount& mount, double gap_m, double max_radius_m);

class MovingObstacleTracker {
 public:
  explicit MovingObstacleTracker(MovingObstacleConfig config = {});

  // The odometry pose at time t (s); scans are placed by the poses around their capture time.
  void observeOdometry(double t_s, const msg::Pose2D& pose);
  // One scan's objects (foregroundObjects) captured at t_s. Without odometry near t_s nothing is tracked.
  void observeScan(double t_s, const std::vector<ScanObject>& objects);
  // The moving tracks, predicted to t_s, in the robot frame of `pose` (the odometry pose at t_s).
  std::vector<MovingObstacle> moving(double t_s, const msg::Pose2D& pose) const;
  // The dynamic tracks (moved dynamic_after_m since first seen and moving within dynamic_memory_s: a
  // person who stopped may walk on), moving or standing, at t_s in the robot frame of `pose`; the moving
  // ones predicted as by moving().
  std::vector<MovingObstacle> dynamic(double t_s, const msg::Pose2D& pose) const;
  std::size_t tracks() const { return tracks_.size(); }

 private:
  struct Observation {
    double t, x, y;  // odometry frame
  };
  struct Track {
    int id;
    std::deque<Observation> seen;  // the last velocity_window_s (at least 2)
    double radius_m;
    double near_m = 0.0;
    double first_x = 0.0, first_y = 0.0;  // where it was first seen (odometry frame)
    double vx = 0.0, vy = 0.0;             // least squares over the window
    double peak_speed = 0.0;               // m/s, the fastest over its life (once predicted)
    bool moved = false;                    // has been dynamic_after_m from where it was first seen
    double last_moving_t = 0.0;            // s, when it last moved (predicted, or first found moved)
    int observations = 1;                  // scans it was seen on, over its life
  };
  std::optional<msg::Pose2D> poseAt(double t_s) const;
  bool predicted(const Track& track) const;  // seen often enough, and moving at a plausible speed
  MovingObstacle inRobotFrame(const Track& track, double t_s, const msg::Pose2D& pose) const;
  static void fitVelocity(Track& track);

  MovingObstacleConfig config_;
  std::deque<std::pair<double, msg::Pose2D>> odometry_;
  std::vector<Track> tracks_;
  int next_id_ = 1;
};

// The moving obstacles as the planner checks them (a value: the obstacle grid carries one; empty: no
// conflicts). A swept point (robot frame) at time t_s conflicts as described above; `clearance_m` is
// the robot's radius plus its safety margin (the object's radius and the prediction margin are added).
struct PredictedObstacles {
  std::vector<MovingObstacle> moving;
  double clearance_m = 0.4;
  double prediction_margin_m = 0.1;
  double predict_s = 2.0;
  bool conflicts(double x, double y, double t_s) const;
  // The first time (s) a path of points sampled every step_s (the first at step_s) conflicts; none: never.
  std::optional<double> firstConflict(const std::vector<std::array<double, 2>>& points, double step_s) const;
};

}  // namespace ffi::repeat
