#pragma once
// Feature flow f(q|r) (DESIGN.md section 1): over the verified matches (u_q, u_r),
//   mean  = (1/N) sum (u_r.x - u_q.x)      the paper's definition
// and robust companions: median, histogram mode, inlier count, and the scale ratio between the point
// sets (spread of the query points over spread of the reference points; > 1 when q is closer).
// Sign: f > 0 means the reference view lies to the left of the query view (turn left to reach it).

#include <opencv2/core.hpp>

#include <vector>

#include "ffi/vision/feature_matcher.hpp"

namespace ffi::vision {

struct FlowConfig {
  double histogram_bin_px = 4.0;  // bin width of the displacement histogram (pixels)
  double mode_window_px = 8.0;    // the mode is the mean of the displacements within this distance of the peak bin
  int min_inliers = 8;            // fewer verified matches: no flow
};

struct FeatureFlow {
  bool valid = false;       // false when there were fewer than min_inliers inliers
  double mean = 0.0;        // px
  double median = 0.0;      // px
  double mode = 0.0;        // px
  int matches = 0;          // mutual matches before verification
  int inliers = 0;          // verified matches
  double scale_ratio = 1.0; // spread(q) / spread(r)
  double mean_displacement = 0.0;  // px, mean |u_r - u_q| (2D), how far the view moved
};

FeatureFlow computeFeatureFlow(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                               const std::vector<FeatureMatch>& matches, const std::vector<int>& inliers,
                               const FlowConfig& config);

}  // namespace ffi::vision
