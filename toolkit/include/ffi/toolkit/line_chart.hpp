#pragma once
// A small line chart drawn with OpenCV: axes with ticks, several series on a left and a right axis,
// a legend. Enough for the toolkit's pictures (flow and inliers per keyframe, tracking over time).

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace ffi::toolkit {

struct ChartSeries {
  std::string label;
  std::vector<double> x, y;
  cv::Scalar colour;       // BGR
  bool right_axis = false;
  bool points = false;     // markers instead of a line
};

struct ChartSpec {
  std::string title, x_label, y_label, y2_label;
  std::vector<ChartSeries> series;
  std::vector<double> horizontal_lines;  // on the left axis, e.g. y = 0
  bool equal_aspect = false;              // x and the left y axis at one scale (a map: metres both ways)
};

cv::Mat drawLineChart(const ChartSpec& spec, cv::Size size = {1000, 360});

}  // namespace ffi::toolkit
