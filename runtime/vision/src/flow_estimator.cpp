#include "ffi/vision/flow_estimator.hpp"

namespace ffi::vision {

double pick(const FeatureFlow& flow, FlowStatistic statistic) {
  switch (statistic) {
    case FlowStatistic::Mean: return flow.mean;
    case FlowStatistic::Median: return flow.median;
    case FlowStatistic::Mode: return flow.mode;
  }
  return flow.mean;
}

FlowEstimator::FlowEstimator(FlowEstimatorConfig config) : config_(config), matcher_(config.matcher) {}

PairFlow FlowEstimator::estimate(const ImageFeatures& query, const ImageFeatures& reference) const {
  PairFlow out;
  out.matches = matcher_.match(query, reference);
  out.inliers = verifyMatches(query.keypoints, reference.keypoints, out.matches, config_.verifier);
  out.flow = computeFeatureFlow(query.keypoints, reference.keypoints, out.matches, out.inliers, config_.flow);
  out.value = pick(out.flow, config_.statistic);
  return out;
}

}  // namespace ffi::vision
