#include "ffi/toolkit/telemetry_plot.hpp"

#include "ffi/toolkit/line_chart.hpp"

namespace ffi::toolkit {

cv::Mat drawTelemetry(const std::vector<repeat::CycleRecord>& records) {
  ChartSeries tracked{"tracked keyframe", {}, {}, cv::Scalar(200, 120, 30), false, false};
  ChartSeries inliers{"best inliers (right axis)", {}, {}, cv::Scalar(170, 170, 170), true, false};
  ChartSeries left{"left", {}, {}, cv::Scalar(40, 160, 40), false, true};
  ChartSeries right{"right", {}, {}, cv::Scalar(30, 30, 220), false, true};
  ChartSeries stops{"stop", {}, {}, cv::Scalar(0, 0, 0), false, true};
  const double t0 = records.empty() ? 0.0 : records.front().t;
  for (const auto& r : records) {
    const double t = r.t - t0;
    if (r.frame) {
      const auto k = static_cast<double>(r.tracked);
      tracked.x.push_back(t);
      tracked.y.push_back(k);
      inliers.x.push_back(t);
      inliers.y.push_back(r.bestInliers());
      if (r.event == 1) left.x.push_back(t), left.y.push_back(k);
      if (r.event == 2) right.x.push_back(t), right.y.push_back(k);
    }
    if (r.decision == repeat::Decision::Stop) {
      stops.x.push_back(t);
      stops.y.push_back(tracked.y.empty() ? 0.0 : tracked.y.back());
    }
  }
  ChartSpec spec;
  spec.title = "repeat: tracked keyframe (dots: turning left / right, black: safety stop) and inliers over time";
  spec.x_label = "time (s)";
  spec.y_label = "keyframe";
  spec.series = {inliers, tracked, left, right, stops};  // inliers first: underneath
  return drawLineChart(spec, {1100, 420});
}

cv::Mat drawTrajectory(const std::vector<repeat::CycleRecord>& records, const std::vector<std::array<double, 2>>& taught) {
  ChartSeries taught_series{"taught (keyframes, ground truth)", {}, {}, cv::Scalar(200, 120, 30), false, true};
  ChartSeries repeated{"repeated (ground truth)", {}, {}, cv::Scalar(30, 30, 220), false, false};
  ChartSeries stops{"stopped", {}, {}, cv::Scalar(0, 0, 0), false, true};
  for (const auto& p : taught) taught_series.x.push_back(p[0]), taught_series.y.push_back(p[1]);
  for (const auto& r : records) {
    if (!r.ground_truth) continue;
    repeated.x.push_back(r.ground_truth->x);
    repeated.y.push_back(r.ground_truth->y);
    if (r.decision == repeat::Decision::Stop) stops.x.push_back(r.ground_truth->x), stops.y.push_back(r.ground_truth->y);
  }
  ChartSpec spec;
  spec.title = "repeat from above: taught keyframes against the repeated path (black: where the robot stopped)";
  spec.x_label = "x (m, world)";
  spec.y_label = "y (m, world)";
  spec.series = {taught_series, repeated, stops};
  return drawLineChart(spec, {900, 700});
}

}  // namespace ffi::toolkit
