#pragma once
// The paper's repeat figure from ffi-repeat telemetry: tracked keyframe index, movement direction and
// inlier count over time.

#include <opencv2/core.hpp>

#include <nlohmann/json.hpp>

#include <vector>

namespace ffi::toolkit {

// `records`: telemetry records as ffi-repeat writes them (docs/telemetry.md).
cv::Mat drawTelemetry(const std::vector<nlohmann::json>& records);

}  // namespace ffi::toolkit
