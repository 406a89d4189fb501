#pragma once
// PairFlow (the estimator's flow between two keyframes) -> mapformat::Edge (as a map stores it): the
// mean, median and mode of the inliers' horizontal displacement, and which of them the estimator took as
// the flow (FlowEstimatorConfig::statistic). A flow without enough inliers is stored as zeros.

#include <cstdint>

#include "ffi/mapformat/map_records.hpp"
#include "ffi/vision/flow_estimator.hpp"

namespace ffi::vision {

mapformat::EdgeFlowStatistic toEdgeFlowStatistic(FlowStatistic statistic);

// The edge K_from -> K_to holding f(K_to | K_from) = `flow`, estimated with `statistic` as its value.
mapformat::Edge edgeFromFlow(const PairFlow& flow, FlowStatistic statistic, mapformat::EdgeKind kind, std::int64_t from_keyframe,
                             std::int64_t to_keyframe);

}  // namespace ffi::vision
