#pragma once
// Picture of a match: reference and query side by side, inlier matches as lines.

#include <opencv2/core.hpp>

#include "ffi/vision/flow_estimator.hpp"

namespace ffi::toolkit {

cv::Mat drawMatches(const cv::Mat& reference, const vision::ImageFeatures& reference_features, const cv::Mat& query,
                    const vision::ImageFeatures& query_features, const vision::PairFlow& result);

}  // namespace ffi::toolkit
