// The toolkit's line chart: a long x label (the benchmark's cell names) is wrapped to fit under the
// plot instead of running off the picture's edge, and categorical x ticks are drawn where given.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cctype>
#include <string>
#include <vector>

#include "ffi/toolkit/line_chart.hpp"

using ffi::toolkit::ChartSeries;
using ffi::toolkit::ChartSpec;
using ffi::toolkit::drawLineChart;
using ffi::toolkit::wrapChartLabel;

namespace {

int textWidth(const std::string& s) {
  int baseline = 0;
  return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline).width;
}

const std::string kNineCells =
    "cell: 1 campus_path1_evening, 2 office_dim, 3 michigan_summer_to_winter, 4 office_start_offset, "
    "5 campus_path1_start_offset, 6 campus_straight_static, 7 campus_straight_dynamic, 8 campus_loop_static, "
    "9 campus_loop_dynamic";

// The rightmost column with ink (darker than light grey) in the rows [top, bottom).
int rightmostInk(const cv::Mat& img, int top, int bottom) {
  cv::Mat grey;
  cv::cvtColor(img.rowRange(top, bottom), grey, cv::COLOR_BGR2GRAY);
  for (int x = grey.cols - 1; x >= 0; --x) {
    double lo = 0;
    cv::minMaxLoc(grey.col(x), &lo);
    if (lo < 150) return x;
  }
  return -1;
}

}  // namespace

TEST(LineChartLabel, ALongLabelIsWrappedAfterItsCommasAndEveryLineFits) {
  const auto lines = wrapChartLabel(kNineCells, 600);
  ASSERT_GE(lines.size(), 3u);
  std::string joined;
  for (const auto& l : lines) {
    EXPECT_LE(textWidth(l), 600) << l;
    EXPECT_NE(l.back(), ' ');
    joined += (joined.empty() ? "" : " ") + l;
  }
  EXPECT_EQ(joined, kNineCells);  // nothing lost
  for (std::size_t i = 1; i < lines.size(); ++i) {
    EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(lines[i][0]))) << "broken inside a cell's name: " << lines[i];
    EXPECT_EQ(lines[i - 1].back(), ',') << lines[i - 1];
  }
}

TEST(LineChartLabel, AShortLabelStaysOneLineAndAnOverlongWordStaysWhole) {
  EXPECT_EQ(wrapChartLabel("x (m)", 600), std::vector<std::string>{"x (m)"});
  EXPECT_TRUE(wrapChartLabel("", 600).empty());
  const std::string word(80, 'w');
  EXPECT_EQ(wrapChartLabel(word + " tail", 100), (std::vector<std::string>{word, "tail"}));
}

TEST(LineChart, TheBenchmarksNineCellNamesStayInsideThePicture) {
  ChartSpec spec;
  spec.title = "End-point distance per run";
  spec.x_label = kNineCells;
  spec.y_label = "end-point distance (m)";
  ChartSeries s;
  s.label = "ffi_vtr";
  s.colour = cv::Scalar(200, 80, 0);
  s.points = true;
  for (int c = 1; c <= 9; ++c) {
    s.x.push_back(c);
    s.y.push_back(0.1 * c);
    spec.x_ticks.emplace_back(c, std::to_string(c));
  }
  spec.series.push_back(s);
  const cv::Mat img = drawLineChart(spec, {1200, 480});
  ASSERT_EQ(img.size(), cv::Size(1200, 480));
  // Below the x tick labels: the label's lines, none of them running to the right edge (one line from
  // the middle used to: ink up to the last column).
  const int rightmost = rightmostInk(img, 480 - 70, 480);
  EXPECT_GT(rightmost, 600);
  EXPECT_LT(rightmost, 1200 - 8);
}
