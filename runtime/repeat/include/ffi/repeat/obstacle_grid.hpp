#pragma once
// The LiDAR scan as a local occupancy grid in the robot frame (DESIGN.md section 8, step 5): the scan
// becomes a PCL point cloud, PCL filters it (crop box, voxel grid, statistical outlier removal) after
// hits on the robot's own parts are removed (those within self_filter_radius_m of the robot's centre, by
// default none: a LiDAR on top sees nothing of its robot); the points are rasterised and inflated by the
// robot radius plus a margin.
//
// Anything else inside the footprint is an obstacle touching the robot (a person who walked into it)
// and blocks every candidate: the soak found the robot driving on at 0.48 m/s while a person overlapped
// its footprint by 0.3 m, when every hit within the footprint was dropped as the robot itself and the
// grid showed free. So the self filter is only as large as the parts the sensor really sees (a mast, a
// bumper), and never reaches the footprint's edge (validated).
//
// Beam semantics follow REP-117: a finite range within [range_min, range_max] is a hit; +inf, or a range
// beyond range_max, is "no return within range" (free); NaN or a finite range below range_min is not a
// measurement; -inf is "a detection too close to measure": not a valid reading either, but something is
// there, so it is put in the grid as a hit at range_min along its beam (unless the self filter covers
// that point). The grid counts the valid beams (hits and no-returns) so that a scan that says nothing (a
// covered or failing sensor) is "unknown", never "free"; and a person pressed against the sensor, whose
// beams are all too close while the rest of the scan is valid, blocks the robot (found by the soak: with
// 44 % of the beams -inf and the person otherwise unseen, every candidate was free). A run of at least
// contact_min_beams neighbouring -inf beams is contact and goes into the grid unfiltered: the soak found
// such a run thinned to a few voxels at range_min whose nearest neighbours were the walls, so the
// statistical outlier filter dropped them all and a person overlapping the footprint by 0.33 m left
// every candidate free (a drive command followed). A shorter run is filtered like any return.
//
// `distance` holds each cell's distance to the nearest filtered point, `points` the points themselves:
// a robot that has come inside its margin (its own place inflated) may still take a path that never
// gets closer to any point than it is now and never touches (escapes(), on the exact point distances;
// trajectory_candidates.hpp), instead of standing for ever.

#include <opencv2/core.hpp>
#include <vector>

#include "ffi/messages/laser_scan.hpp"
#include "ffi/repeat/moving_obstacles.hpp"

namespace ffi::repeat {

struct ObstacleGridConfig {
  double size_m = 8.0;            // grid side, centred on the robot
  double cell_m = 0.05;           // cell size
  double max_range_m = 6.0;       // crop: points further away are ignored
  double self_filter_radius_m = 0.0;  // hits this close to the robot's centre are its own parts (0: none)
  double voxel_m = 0.05;          // voxel-grid leaf size
  int outlier_neighbours = 6;     // statistical outlier removal: neighbours considered
  double outlier_stddev = 2.0;    // ... and the allowed spread (standard deviations)
  int contact_min_beams = 3;      // this many neighbouring beams too close to measure are contact: never filtered out
  double robot_radius_m = 0.3;    // inflation = robot radius + margin
  double safety_margin_m = 0.1;
  double lidar_x_m = 0.0, lidar_y_m = 0.0;  // sensor position in the robot frame
};

struct ObstacleGrid {
  cv::Mat occupied;  // CV_8U, 255 = a filtered LiDAR point in the cell
  cv::Mat inflated;  // CV_8U, 255 = within robot radius + margin of an occupied cell
  cv::Mat distance;  // CV_32F, metres from the cell to the nearest occupied cell (empty: nothing occupied)
  std::vector<cv::Point2f> points;  // the filtered points (robot frame, m), for exact distances inside the margin
  double robot_radius_m = 0.3;
  double cell_m = 0.05;
  double voxel_m = 0.05;
  int points_in = 0, points_kept = 0;  // before and after filtering
  int beams = 0, valid_beams = 0;      // beams of the scan; hits plus no-returns (REP-117)
  // Moving obstacles predicted over the candidates' horizon (moving_obstacles.hpp); the loop fills it in
  // from its tracker after the grid is built; empty: the grid alone decides.
  PredictedObstacles predicted;
  double validFraction() const { return beams > 0 ? static_cast<double>(valid_beams) / beams : 0.0; }
  // Robot-frame metres -> cell (x forward is up in the image, y left is left).
  cv::Point toCell(double x, double y) const;
  bool blocked(double x, double y) const;  // inflated; outside the grid counts as free
  double distanceAt(double x, double y) const;  // to the nearest occupied cell (m); +inf when none or outside
  double pointDistance(double x, double y) const;  // to the nearest filtered point itself (m); +inf when none
  // Inside the margin: (x, y) is no closer to any point than `from_m` (pointDistance where the robot is;
  // 5 mm for the ripple of a surface sampled once a voxel) and the footprint there clears every point by
  // more than half a voxel. Exact point distances, not the cells': those overstate the true one by up
  // to a cell diagonal (0.07 m), and a robot 0.34 m from a desk (0.06 m inside radius + margin, 0.04 m
  // clear of it) could then never escape (office soak, session 19, seed 113: 100 s "blocked" in the
  // walkway). No points: false. The 5 mm is per cycle: over many cycles an escape may edge nearer,
  // down to the half-voxel floor.
  bool escapes(double x, double y, double from_m) const;
};

ObstacleGrid buildObstacleGrid(const msg::LaserScan& scan, const ObstacleGridConfig& config);

}  // namespace ffi::repeat
