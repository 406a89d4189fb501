#include "ffi/toolkit/telemetry_plot.hpp"

#include "ffi/toolkit/line_chart.hpp"

namespace ffi::toolkit {

cv::Mat drawTelemetry(const std::vector<nlohmann::json>& records) {
  ChartSeries tracked{"tracked keyframe", {}, {}, cv::Scalar(200, 120, 30), false, false};
  ChartSeries inliers{"best inliers (right axis)", {}, {}, cv::Scalar(170, 170, 170), true, false};
  ChartSeries left{"left", {}, {}, cv::Scalar(40, 160, 40), false, true};
  ChartSeries right{"right", {}, {}, cv::Scalar(30, 30, 220), false, true};
  ChartSeries stops{"stop", {}, {}, cv::Scalar(0, 0, 0), false, true};
  double t0 = records.empty() ? 0.0 : records.front().value("t", 0.0);
  for (const auto& r : records) {
    const double t = r.value("t", 0.0) - t0;
    if (r.contains("tracked")) {
      tracked.x.push_back(t);
      tracked.y.push_back(r["tracked"].get<double>());
      int best = 0;
      for (const auto& m : r.value("matched", nlohmann::json::array())) best = std::max(best, m.value("inliers", 0));
      inliers.x.push_back(t);
      inliers.y.push_back(best);
      const int event = r.value("event", 0);
      if (event == 1) left.x.push_back(t), left.y.push_back(r["tracked"].get<double>());
      if (event == 2) right.x.push_back(t), right.y.push_back(r["tracked"].get<double>());
    }
    if (r.value("decision", std::string()) == "stop") {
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

}  // namespace ffi::toolkit
