#pragma once
// Pictures of a world: the floor plan from above (walls, boxes, pillars, teach path, agents' paths,
// robot) and a LiDAR scan around the robot.

#include <opencv2/core.hpp>

#include <vector>

#include "ffi/messages/laser_scan.hpp"
#include "ffi/sim/base_simulator.hpp"
#include "ffi/sim/scene.hpp"

namespace ffi::sim {

struct TopDownView {
  cv::Mat image;
  double pixels_per_m = 40.0;
  Vec2 origin;  // world coordinates of the image's bottom-left corner
  cv::Point toPixel(Vec2 p) const;
};

// The plan, fitted into about `max_side` pixels.
TopDownView drawTopDown(const World& world, const std::vector<AgentState>& agents, const Pose& robot, int max_side = 1200);
// Adds a path (e.g. a taught or repeated trajectory) in `colour` (BGR).
void drawPath(TopDownView& view, const std::vector<Vec2>& path, const cv::Scalar& colour, int thickness = 2);
// A scan's end points around the robot, in the robot's frame (x up), with range rings.
cv::Mat drawScan(const msg::LaserScan& scan, int size = 600);

}  // namespace ffi::sim
