#include "ffi/sim/world_drawing.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "ffi/sim/geometry.hpp"

namespace ffi::sim {

cv::Point TopDownView::toPixel(Vec2 p) const {
  return {static_cast<int>(std::lround((p.x - origin.x) * pixels_per_m)),
          image.rows - 1 - static_cast<int>(std::lround((p.y - origin.y) * pixels_per_m))};
}

TopDownView drawTopDown(const World& world, const std::vector<AgentState>& agents, const Pose& robot, int max_side) {
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  const auto extend = [&](Vec2 p) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  };
  for (const auto& w : world.walls) extend(w.from), extend(w.to);
  for (const auto& b : world.boxes) for (const auto& [p, q] : boxEdges(b)) extend(p);
  for (const auto& p : world.pillars) extend({p.centre.x - p.radius, p.centre.y - p.radius}), extend({p.centre.x + p.radius, p.centre.y + p.radius});
  for (const auto& p : world.teach_path) extend(p);
  for (const auto& a : world.agents) for (const auto& p : a.waypoints) extend(p);
  extend({robot.x, robot.y});
  const double margin = 1.0;
  x0 -= margin, y0 -= margin, x1 += margin, y1 += margin;
  TopDownView view;
  view.pixels_per_m = std::min(80.0, max_side / std::max(x1 - x0, y1 - y0));
  view.origin = {x0, y0};
  view.image = cv::Mat(static_cast<int>((y1 - y0) * view.pixels_per_m) + 1, static_cast<int>((x1 - x0) * view.pixels_per_m) + 1,
                       CV_8UC3, cv::Scalar(250, 250, 250));
  cv::Mat& img = view.image;
  // 1 m grid.
  for (double x = std::ceil(x0); x <= x1; x += 1.0) cv::line(img, view.toPixel({x, y0}), view.toPixel({x, y1}), cv::Scalar(232, 232, 232));
  for (double y = std::ceil(y0); y <= y1; y += 1.0) cv::line(img, view.toPixel({x0, y}), view.toPixel({x1, y}), cv::Scalar(232, 232, 232));
  for (const auto& w : world.walls) cv::line(img, view.toPixel(w.from), view.toPixel(w.to), cv::Scalar(40, 40, 40), 3, cv::LINE_AA);
  for (const auto& b : world.boxes) {
    std::vector<cv::Point> poly;
    for (const auto& [p, q] : boxEdges(b)) poly.push_back(view.toPixel(p));
    cv::fillConvexPoly(img, poly, cv::Scalar(120, 120, 160), cv::LINE_AA);
  }
  for (const auto& p : world.pillars) {
    cv::circle(img, view.toPixel(p.centre), std::max(2, static_cast<int>(p.radius * view.pixels_per_m)), cv::Scalar(90, 90, 90), cv::FILLED, cv::LINE_AA);
  }
  for (const auto& a : world.agents) {
    std::vector<Vec2> path = a.waypoints;
    if (a.loop && path.size() > 1) path.push_back(path.front());
    drawPath(view, path, cv::Scalar(0, 140, 255), 1);
  }
  for (const auto& a : agents) {
    cv::circle(img, view.toPixel(a.position), std::max(3, static_cast<int>(a.radius * view.pixels_per_m)), cv::Scalar(0, 110, 230), cv::FILLED, cv::LINE_AA);
  }
  drawPath(view, world.teach_path, cv::Scalar(200, 120, 30), 2);
  const cv::Point c = view.toPixel({robot.x, robot.y});
  cv::circle(img, c, std::max(3, static_cast<int>(world.robot.radius * view.pixels_per_m)), cv::Scalar(40, 160, 40), 2, cv::LINE_AA);
  cv::line(img, c, view.toPixel({robot.x + 0.6 * std::cos(robot.theta), robot.y + 0.6 * std::sin(robot.theta)}), cv::Scalar(40, 160, 40), 2, cv::LINE_AA);
  cv::rectangle(img, cv::Rect(0, 0, img.cols, 28), cv::Scalar(250, 250, 250), cv::FILLED);
  cv::putText(img, world.name + (world.scenario.empty() ? "" : " / " + world.scenario) + "   grid 1 m   blue: teach path   orange: agents   green: robot",
              {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  return view;
}

void drawPath(TopDownView& view, const std::vector<Vec2>& path, const cv::Scalar& colour, int thickness) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    cv::line(view.image, view.toPixel(path[i - 1]), view.toPixel(path[i]), colour, thickness, cv::LINE_AA);
  }
}

cv::Mat drawScan(const msg::LaserScan& scan, int size) {
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(255, 255, 255));
  const double scale = (size / 2.0 - 10) / std::max(scan.range_max, 1.0);
  const cv::Point c(size / 2, size / 2);
  for (int r = 1; r <= static_cast<int>(scan.range_max); ++r) {
    if (r % 5 == 0 || scan.range_max <= 10) cv::circle(img, c, static_cast<int>(r * scale), cv::Scalar(225, 225, 225), 1);
  }
  int valid = 0;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    if (!std::isfinite(r)) continue;
    ++valid;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    // Robot frame x forward drawn upwards, y left drawn to the left.
    const cv::Point p(c.x - static_cast<int>(r * std::sin(a) * scale), c.y - static_cast<int>(r * std::cos(a) * scale));
    cv::circle(img, p, 2, cv::Scalar(30, 30, 200), cv::FILLED);
  }
  cv::arrowedLine(img, c, {c.x, c.y - 25}, cv::Scalar(40, 160, 40), 2);
  cv::putText(img, "LiDAR: " + std::to_string(valid) + "/" + std::to_string(scan.ranges.size()) + " returns, rings 5 m",
              {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  return img;
}

}  // namespace ffi::sim
