#include "ffi/vision/edge_record.hpp"

namespace ffi::vision {

mapformat::EdgeFlowStatistic toEdgeFlowStatistic(FlowStatistic statistic) {
  switch (statistic) {
    case FlowStatistic::Mean: return mapformat::EdgeFlowStatistic::Mean;
    case FlowStatistic::Median: return mapformat::EdgeFlowStatistic::Median;
    case FlowStatistic::Mode: return mapformat::EdgeFlowStatistic::Mode;
  }
  return mapformat::EdgeFlowStatistic::Mode;
}

mapformat::Edge edgeFromFlow(const PairFlow& p, FlowStatistic statistic, mapformat::EdgeKind kind, std::int64_t from_keyframe,
                             std::int64_t to_keyframe) {
  const FeatureFlow& f = p.flow;
  mapformat::Edge e;
  e.kind = kind;
  e.from_keyframe = from_keyframe;
  e.to_keyframe = to_keyframe;
  e.flow_mean = f.valid ? f.mean : 0.0;
  e.flow_median = f.valid ? f.median : 0.0;
  e.flow_mode = f.valid ? f.mode : 0.0;
  e.matches = f.matches;
  e.inliers = f.valid ? f.inliers : 0;
  e.scale_ratio = f.valid ? f.scale_ratio : 1.0;
  e.flow_statistic = toEdgeFlowStatistic(statistic);
  return e;
}

}  // namespace ffi::vision
