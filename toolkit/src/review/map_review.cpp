#include "ffi/toolkit/map_review.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "ffi/toolkit/line_chart.hpp"

namespace ffi::toolkit {

using mapformat::Edge;
using mapformat::EdgeKind;

namespace {

std::string format(const char* pattern, double a, double b = 0.0) {
  char text[160];
  std::snprintf(text, sizeof text, pattern, a, b);
  return text;
}

const std::vector<cv::Scalar> kPalette{{200, 120, 30}, {40, 140, 40}, {30, 60, 200}, {160, 60, 160}, {20, 150, 190}, {90, 90, 90}};

}  // namespace

std::vector<MapWarning> reviewMap(const mapformat::MapStore& map, const ReviewThresholds& t) {
  std::vector<MapWarning> out;
  const auto segments = map.segments();
  std::set<std::int64_t> routed;
  for (const auto& r : map.routes()) {
    for (const auto& span : r.spans) routed.insert(span.segment_id);
  }
  std::map<std::int64_t, std::int64_t> segment_of;
  for (const auto& seg : segments) {
    for (const auto& h : map.keyframeHeaders(seg.id)) segment_of[h.id] = seg.id;
  }
  std::set<std::int64_t> joined;  // segments touched by a junction edge
  for (const Edge& e : map.edges()) {
    if (e.kind == EdgeKind::Junction) joined.insert(segment_of[e.from_keyframe]), joined.insert(segment_of[e.to_keyframe]);
  }
  for (const auto& seg : segments) {
    const auto headers = map.keyframeHeaders(seg.id);
    std::map<std::int64_t, Edge> next;
    for (const Edge& e : map.edgesOfSegment(seg.id)) {
      if (e.kind == EdgeKind::Temporal) next[e.from_keyframe] = e;
    }
    for (std::size_t i = 0; i < headers.size(); ++i) {
      const auto& h = headers[i];
      if (h.feature_count < t.few_features) {
        out.push_back({seg.name, "few_features", "keyframe " + std::to_string(h.id) + " (seq " + std::to_string(h.seq) + ") has only " +
                                                     std::to_string(h.feature_count) + " features", h.id});
      }
      if (i + 1 >= headers.size()) continue;
      const auto& n = headers[i + 1];
      const double d = std::hypot(n.odom.x - h.odom.x, n.odom.y - h.odom.y);
      const double dt = (n.stamp_ns - h.stamp_ns) / 1e9;
      if (d > t.long_gap_m || dt > t.long_gap_s) {
        out.push_back({seg.name, "long_gap", format("%.1f m and ", d) + format("%.1f s between keyframes ", dt) + std::to_string(h.id) +
                                                 " and " + std::to_string(n.id), h.id});
      }
      const auto it = next.find(h.id);
      if (it == next.end()) {
        out.push_back({seg.name, "no_flow", "no temporal edge from keyframe " + std::to_string(h.id) + " to the next", h.id});
        continue;
      }
      const Edge& e = it->second;
      if (e.inliers == 0) {
        out.push_back({seg.name, "no_flow", "keyframes " + std::to_string(h.id) + " and " + std::to_string(n.id) + " do not match (a gap in the segment)", h.id});
      } else if (e.inliers < t.few_inliers) {
        out.push_back({seg.name, "few_inliers", "only " + std::to_string(e.inliers) + " verified matches between keyframes " +
                                                    std::to_string(h.id) + " and " + std::to_string(n.id), h.id});
      }
      if (std::abs(e.flow()) > t.sharp_turn_px) {
        out.push_back({seg.name, "sharp_turn", format("flow of %.0f px between keyframes ", e.flow()) + std::to_string(h.id) + " and " +
                                                   std::to_string(n.id) + ": a sharp turn covered by few keyframes", h.id});
      }
    }
    if (segments.size() > 1 && !routed.count(seg.id) && !joined.count(seg.id)) {
      out.push_back({seg.name, "unconnected", "segment '" + seg.name + "' is in no route and joined to no other segment (ffi-map stitch)", 0});
    }
  }
  return out;
}

cv::Mat drawFlowPlot(const mapformat::MapStore& map, const mapformat::Segment& segment) {
  const auto headers = map.keyframeHeaders(segment.id);
  std::map<std::int64_t, Edge> next;
  for (const Edge& e : map.edgesOfSegment(segment.id)) {
    if (e.kind == EdgeKind::Temporal) next[e.from_keyframe] = e;
  }
  ChartSpec spec;
  spec.title = "segment '" + segment.name + "': feature flow f(K[i+1] | K[i]) and inliers per keyframe";
  spec.x_label = "keyframe index";
  spec.y_label = "flow (px)";
  spec.y2_label = "inliers";
  spec.horizontal_lines = {0.0};
  // The edges' flow (the statistic the build took, named in the legend) and the median beside it, unless
  // the median is that statistic; schema 1 maps migrate without a mean, so the mean is not drawn.
  const auto statistic = next.empty() ? mapformat::EdgeFlowStatistic::Mode : next.begin()->second.flow_statistic;
  ChartSeries flow{"flow, " + std::string(mapformat::toString(statistic)) + " (px)", {}, {}, cv::Scalar(200, 120, 30), false, false};
  ChartSeries median{"median (px)", {}, {}, cv::Scalar(90, 180, 250), false, true};
  ChartSeries inliers{"inliers", {}, {}, cv::Scalar(40, 140, 40), true, false};
  for (std::size_t i = 0; i < headers.size(); ++i) {
    const auto it = next.find(headers[i].id);
    if (it == next.end()) continue;
    flow.x.push_back(static_cast<double>(i));
    flow.y.push_back(it->second.flow());
    median.x.push_back(static_cast<double>(i));
    median.y.push_back(it->second.flow_median);
    inliers.x.push_back(static_cast<double>(i));
    inliers.y.push_back(it->second.inliers);
  }
  spec.series = {flow};
  if (statistic != mapformat::EdgeFlowStatistic::Median) spec.series.push_back(median);
  spec.series.push_back(inliers);
  return drawLineChart(spec);
}

cv::Mat drawKeyframePositions(const mapformat::MapStore& map, int size) {
  const auto segments = map.segments();
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  std::map<std::int64_t, mapformat::KeyframeHeader> all;
  bool ground_truth = false;
  for (const auto& seg : segments) {
    for (const auto& h : map.keyframeHeaders(seg.id)) {
      all[h.id] = h;
      const auto& p = h.ground_truth ? *h.ground_truth : h.odom;
      ground_truth = ground_truth || h.ground_truth.has_value();
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
  }
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(255, 255, 255));
  if (all.empty()) return img;
  const double span = std::max({x1 - x0, y1 - y0, 1.0}) * 1.1;
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2, scale = (size - 60) / span;
  const auto toPixel = [&](const mapformat::Pose2D& p) {
    return cv::Point(static_cast<int>(size / 2 + (p.x - cx) * scale), static_cast<int>(size / 2 + 15 - (p.y - cy) * scale));
  };
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const cv::Scalar colour = kPalette[s % kPalette.size()];
    const auto headers = map.keyframeHeaders(segments[s].id);
    for (std::size_t i = 0; i < headers.size(); ++i) {
      const auto& h = headers[i];
      const cv::Point p = toPixel(h.ground_truth ? *h.ground_truth : h.odom);
      if (i > 0) cv::line(img, toPixel(headers[i - 1].ground_truth ? *headers[i - 1].ground_truth : headers[i - 1].odom), p, colour, 1, cv::LINE_AA);
      cv::circle(img, p, 3, colour, cv::FILLED, cv::LINE_AA);
    }
    if (!headers.empty()) {
      cv::putText(img, segments[s].name, toPixel(headers.front().ground_truth ? *headers.front().ground_truth : headers.front().odom) + cv::Point(6, -6),
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_AA);
    }
  }
  for (const Edge& e : map.edges()) {
    if (e.kind != EdgeKind::Junction) continue;
    const auto& a = all[e.from_keyframe];
    const auto& b = all[e.to_keyframe];
    cv::line(img, toPixel(a.ground_truth ? *a.ground_truth : a.odom), toPixel(b.ground_truth ? *b.ground_truth : b.odom), cv::Scalar(0, 0, 230), 2, cv::LINE_AA);
  }
  cv::putText(img, std::string("keyframes from above (") + (ground_truth ? "ground truth" : "odometry") + format("), %.1f m across", span),
              {10, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  return img;
}

cv::Mat drawMapOverview(const mapformat::MapStore& map) {
  std::vector<cv::Mat> parts;
  for (const auto& seg : map.segments()) parts.push_back(drawFlowPlot(map, seg));
  cv::Mat positions = drawKeyframePositions(map, 700);
  cv::Mat padded(positions.rows, 1000, CV_8UC3, cv::Scalar(255, 255, 255));
  positions.copyTo(padded(cv::Rect((1000 - positions.cols) / 2, 0, positions.cols, positions.rows)));
  parts.push_back(padded);
  cv::Mat out;
  cv::vconcat(parts, out);
  return out;
}

}  // namespace ffi::toolkit
