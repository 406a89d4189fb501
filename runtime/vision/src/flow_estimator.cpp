#include "ffi/vision/flow_estimator.hpp"

#include <chrono>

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
  using Clock = std::chrono::steady_clock;
  const auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  PairFlow out;
  const auto t0 = Clock::now();
  out.matches = matcher_.match(query, reference);
  const auto t1 = Clock::now();
  out.inliers = verifyMatches(query.keypoints, reference.keypoints, out.matches, config_.verifier);
  const auto t2 = Clock::now();
  out.match_ms = ms(t0, t1);
  out.verify_ms = ms(t1, t2);
  out.flow = computeFeatureFlow(query.keypoints, reference.keypoints, out.matches, out.inliers, config_.flow);
  out.value = pick(out.flow, config_.statistic);
  return out;
}

}  // namespace ffi::vision
