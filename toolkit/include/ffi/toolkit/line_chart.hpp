#pragma once
// A small line chart drawn with OpenCV: axes with ticks, several series on a left and a right axis,
// a legend. Enough for the toolkit's pictures (flow and inliers per keyframe, tracking over time).

#include <opencv2/core.hpp>

#include <string>
#include <utility>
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
  // Categorical x ticks (position, label), e.g. cells 1..n; empty: numeric ticks at a "nice" step.
  std::vector<std::pair<double, std::string>> x_ticks;
  bool equal_aspect = false;              // x and the left y axis at one scale (a map: metres both ways)
};

// The x label is wrapped at ", " (or spaces) into as many lines as it needs under the plot.
cv::Mat drawLineChart(const ChartSpec& spec, cv::Size size = {1000, 360});

// Splits `text` into lines no wider than `max_width_px` in the chart's label font, breaking after ", "
// where it can and at spaces otherwise; a single word wider than the line stays whole on its own line.
std::vector<std::string> wrapChartLabel(const std::string& text, int max_width_px);

}  // namespace ffi::toolkit
