#pragma once
// What an engineer looks at between teaching and repeating: warnings about a map, and its pictures
// (feature flow and inliers per keyframe, keyframe positions from above).

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "ffi/mapformat/map_store.hpp"

namespace ffi::toolkit {

struct ReviewThresholds {
  int few_features = 200;          // keyframes with fewer features are weak for tracking
  int few_inliers = 60;            // edges with fewer verified matches: tracking may lose the route there
  double long_gap_m = 1.5;         // keyframes further apart (odometry) leave a gap
  double long_gap_s = 8.0;         // ... or further apart in time
  double sharp_turn_px = 60.0;     // |edge flow| above this: a sharp turn covered by few keyframes
};

struct MapWarning {
  std::string segment;
  std::string kind;     // few_features, few_inliers, long_gap, sharp_turn, no_flow, unconnected
  std::string message;
  std::int64_t keyframe_id = 0;  // 0 when about a whole segment
};

std::vector<MapWarning> reviewMap(const mapformat::MapStore& map, const ReviewThresholds& thresholds = {});

// Flow (mean, mode) and inliers per keyframe of one segment: the paper's flow figure.
cv::Mat drawFlowPlot(const mapformat::MapStore& map, const mapformat::Segment& segment);
// Keyframe positions from above (odometry, and ground truth where stored), one colour per segment,
// junction edges dashed.
cv::Mat drawKeyframePositions(const mapformat::MapStore& map, int size = 700);
// Everything above in one picture, for `ffi-map inspect --plot`.
cv::Mat drawMapOverview(const mapformat::MapStore& map);

}  // namespace ffi::toolkit
