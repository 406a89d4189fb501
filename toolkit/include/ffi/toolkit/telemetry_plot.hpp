#pragma once
// Pictures of an ffi-repeat run from its telemetry: the paper's repeat figure (tracked keyframe index,
// movement direction and inliers over time) and, for simulator runs, the repeated path from above
// against the taught keyframes.

#include <opencv2/core.hpp>

#include <array>
#include <vector>

#include "ffi/repeat/cycle_record.hpp"

namespace ffi::toolkit {

cv::Mat drawTelemetry(const std::vector<repeat::CycleRecord>& records);
// `taught`: keyframe positions (world frame, from the map's ground truth; may be empty). Records without
// ground truth are skipped.
cv::Mat drawTrajectory(const std::vector<repeat::CycleRecord>& records, const std::vector<std::array<double, 2>>& taught);

}  // namespace ffi::toolkit
