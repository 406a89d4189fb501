#include "ffi/toolkit/line_chart.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ffi::toolkit {

namespace {

struct Range {
  double lo = 0.0, hi = 1.0;
  void include(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

// A "nice" tick step (1, 2 or 5 times a power of ten) for about five ticks over the range.
double niceStep(const Range& r) {
  const double raw = std::max(r.hi - r.lo, 1e-9) / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  return raw / mag < 1.5 ? mag : raw / mag < 3.5 ? 2 * mag : raw / mag < 7.5 ? 5 * mag : 10 * mag;
}

// Rounds the range outwards to a "nice" step and returns the step.
double niceTicks(Range& r) {
  if (r.hi - r.lo < 1e-9) r.hi = r.lo + 1.0;
  const double step = niceStep(r);
  r.lo = std::floor(r.lo / step) * step;
  r.hi = std::ceil(r.hi / step) * step;
  return step;
}

// A tick label with as many decimals as the tick step needs (0.05 steps: 2).
std::string label(double v, double step) {
  int digits = 0;
  while (digits < 4 && std::abs(step * std::pow(10.0, digits) - std::round(step * std::pow(10.0, digits))) > 1e-6) ++digits;
  if (std::abs(v) < 1e-12) v = 0.0;
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

constexpr double kLabelScale = 0.45;
constexpr int kLabelLineStep = 18;  // px between wrapped lines of the x label

int labelWidth(const std::string& text) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, kLabelScale, 1, &baseline).width;
}

}  // namespace

std::vector<std::string> wrapChartLabel(const std::string& text, int max_width_px) {
  // Pieces end after ", " where there is one, else after a space: "cell: 1 a, 2 b" -> "cell: 1 a, ", "2 b".
  std::vector<std::string> pieces;
  const std::string sep = text.find(", ") != std::string::npos ? ", " : " ";
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t next = text.find(sep, at);
    const std::size_t end = next == std::string::npos ? text.size() : next + sep.size();
    pieces.push_back(text.substr(at, end - at));
    at = end;
  }
  const auto trimmed = [](std::string t) {
    while (!t.empty() && t.back() == ' ') t.pop_back();
    return t;
  };
  std::vector<std::string> lines;
  std::string line;
  for (const auto& piece : pieces) {
    if (!line.empty() && labelWidth(trimmed(line + piece)) > max_width_px) {
      lines.push_back(trimmed(line));
      line = piece;
    } else {
      line += piece;
    }
  }
  if (const std::string last = trimmed(line); !last.empty()) lines.push_back(last);
  return lines;
}

cv::Mat drawLineChart(const ChartSpec& spec, cv::Size size) {
  cv::Mat img(size, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto x_label_lines = wrapChartLabel(spec.x_label, size.width - 40);
  const int extra_lines = std::max(0, static_cast<int>(x_label_lines.size()) - 1);
  const cv::Rect plot(70, 60, size.width - 140, std::max(40, size.height - 110 - kLabelLineStep * extra_lines));
  Range xr{1e18, -1e18}, yl{1e18, -1e18}, yr{1e18, -1e18};
  bool has_right = false;
  for (const auto& s : spec.series) {
    for (double x : s.x) xr.include(x);
    for (double y : s.y) (s.right_axis ? yr : yl).include(y);
    has_right = has_right || s.right_axis;
  }
  for (double h : spec.horizontal_lines) yl.include(h);
  if (xr.lo > xr.hi) xr = {0, 1};
  if (yl.lo > yl.hi) yl = {0, 1};
  if (yr.lo > yr.hi) yr = {0, 1};
  double xs = niceTicks(xr), ys = niceTicks(yl);
  const double ys2 = has_right ? niceTicks(yr) : 1.0;
  if (spec.equal_aspect) {
    // One metre as many pixels along x as along y: widen the narrower (ticked) range about its centre;
    // its ticks then start at the first multiple of the step inside it.
    const double per_px = std::max((xr.hi - xr.lo) / plot.width, (yl.hi - yl.lo) / plot.height);
    const double cx = 0.5 * (xr.lo + xr.hi), cy = 0.5 * (yl.lo + yl.hi);
    xr = {cx - 0.5 * per_px * plot.width, cx + 0.5 * per_px * plot.width};
    yl = {cy - 0.5 * per_px * plot.height, cy + 0.5 * per_px * plot.height};
    xs = std::max(xs, niceStep(xr));
    ys = std::max(ys, niceStep(yl));
  }
  const auto firstTick = [](double lo, double step) { return std::ceil(lo / step - 1e-9) * step; };
  const auto px = [&](double x) { return plot.x + static_cast<int>((x - xr.lo) / (xr.hi - xr.lo) * plot.width); };
  const auto py = [&](double y, const Range& r) { return plot.y + plot.height - static_cast<int>((y - r.lo) / (r.hi - r.lo) * plot.height); };
  const cv::Scalar grid(235, 235, 235), ink(60, 60, 60);
  const auto xTick = [&](double x, const std::string& text) {
    cv::line(img, {px(x), plot.y}, {px(x), plot.y + plot.height}, grid);
    cv::putText(img, text, {px(x) - 10, plot.y + plot.height + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.42, ink, 1, cv::LINE_AA);
  };
  if (spec.x_ticks.empty()) {
    for (double x = firstTick(xr.lo, xs); x <= xr.hi + 1e-9; x += xs) xTick(x, label(x, xs));
  } else {
    for (const auto& [x, text] : spec.x_ticks) {
      if (x >= xr.lo && x <= xr.hi) xTick(x, text);
    }
  }
  for (double y = firstTick(yl.lo, ys); y <= yl.hi + 1e-9; y += ys) {
    cv::line(img, {plot.x, py(y, yl)}, {plot.x + plot.width, py(y, yl)}, grid);
    cv::putText(img, label(y, ys), {8, py(y, yl) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.42, ink, 1, cv::LINE_AA);
  }
  if (has_right) {
    for (double y = firstTick(yr.lo, ys2); y <= yr.hi + 1e-9; y += ys2) {
      cv::putText(img, label(y, ys2), {plot.x + plot.width + 8, py(y, yr) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.42, ink, 1, cv::LINE_AA);
    }
  }
  for (double h : spec.horizontal_lines) cv::line(img, {plot.x, py(h, yl)}, {plot.x + plot.width, py(h, yl)}, cv::Scalar(150, 150, 150), 1);
  cv::rectangle(img, plot, ink, 1);
  for (const auto& s : spec.series) {
    const Range& r = s.right_axis ? yr : yl;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      const cv::Point p(px(s.x[i]), py(s.y[i], r));
      if (s.points) {
        cv::circle(img, p, 3, s.colour, cv::FILLED, cv::LINE_AA);
      } else if (i > 0 && std::isfinite(s.y[i - 1])) {
        cv::line(img, {px(s.x[i - 1]), py(s.y[i - 1], r)}, p, s.colour, 2, cv::LINE_AA);
      }
    }
  }
  cv::putText(img, spec.title, {plot.x, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, ink, 1, cv::LINE_AA);
  // The x label under the axis, centred, one or more lines (the last at the old single line's place).
  const int first_baseline = plot.y + plot.height + 40;
  for (std::size_t i = 0; i < x_label_lines.size(); ++i) {
    const int x = std::max(8, size.width / 2 - labelWidth(x_label_lines[i]) / 2);
    cv::putText(img, x_label_lines[i], {x, first_baseline + kLabelLineStep * static_cast<int>(i)}, cv::FONT_HERSHEY_SIMPLEX, kLabelScale, ink, 1, cv::LINE_AA);
  }
  cv::putText(img, spec.y_label, {8, plot.y - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  if (has_right) cv::putText(img, spec.y2_label, {plot.x + plot.width - 60, plot.y - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  int lx = plot.x + plot.width - 10;
  for (auto it = spec.series.rbegin(); it != spec.series.rend(); ++it) {
    int baseline = 0;
    const cv::Size t = cv::getTextSize(it->label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline);
    lx -= t.width + 30;
    cv::line(img, {lx, 38}, {lx + 18, 38}, it->colour, 3);
    cv::putText(img, it->label, {lx + 22, 43}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  }
  return img;
}

}  // namespace ffi::toolkit
