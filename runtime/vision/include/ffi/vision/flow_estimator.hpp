#pragma once
// The whole image-pair pipeline on extracted features: match, verify by RANSAC, compute the flow.

#include <vector>

#include "ffi/vision/feature_flow.hpp"
#include "ffi/vision/feature_matcher.hpp"
#include "ffi/vision/geometric_verifier.hpp"
#include "ffi/vision/image_features.hpp"

namespace ffi::vision {

enum class FlowStatistic { Mean, Median, Mode };

struct PairFlow {
  FeatureFlow flow;
  std::vector<FeatureMatch> matches;  // mutual matches
  std::vector<int> inliers;           // indices into matches
  // The statistic the caller configured as "the" flow (FlowEstimatorConfig::statistic).
  double value = 0.0;
  // Wall time of the two costly steps (milliseconds), for the repeat loop's stage timings.
  double match_ms = 0.0;
  double verify_ms = 0.0;
};

struct FlowEstimatorConfig {
  MatcherConfig matcher;
  VerifierConfig verifier;
  FlowConfig flow;
  FlowStatistic statistic = FlowStatistic::Mode;  // which statistic PairFlow::value reports
};

class FlowEstimator {
 public:
  explicit FlowEstimator(FlowEstimatorConfig config = {});
  // f(query | reference)
  PairFlow estimate(const ImageFeatures& query, const ImageFeatures& reference) const;
  const FlowEstimatorConfig& config() const { return config_; }

 private:
  FlowEstimatorConfig config_;
  FeatureMatcher matcher_;
};

double pick(const FeatureFlow& flow, FlowStatistic statistic);

}  // namespace ffi::vision
