#include "ffi/vision/shift_scale_ransac.hpp"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ffi::vision {

namespace {

struct PointPair {
  cv::Point2d q, r;
};

PointPair pairOf(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points, const FeatureMatch& m) {
  return {query_points[static_cast<std::size_t>(m.query)], reference_points[static_cast<std::size_t>(m.reference)]};
}

// MSAC: the cost of a model is the sum over all matches of min(d^2, threshold^2), so among hypotheses
// with similar inlier counts the one that fits its inliers more closely wins.
struct Score {
  double cost = 0.0;
  std::vector<int> inliers;
};

Score scoreOf(const std::vector<PointPair>& pairs, const ShiftScaleModel& model, double threshold_px) {
  const double t2 = threshold_px * threshold_px;
  Score s;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const cv::Point2d d = pairs[i].r - (model.scale * pairs[i].q + model.shift);
    const double d2 = d.dot(d);
    if (d2 <= t2) {
      s.inliers.push_back(static_cast<int>(i));
      s.cost += d2;
    } else {
      s.cost += t2;  // NaN (a non-finite point) counts as an outlier too
    }
  }
  return s;
}

ShiftScaleFit leastSquares(const std::vector<PointPair>& pairs, const std::vector<int>& subset) {
  ShiftScaleFit fit;
  if (subset.size() < 2) return fit;
  cv::Point2d mq(0, 0), mr(0, 0);
  for (const int i : subset) {
    mq += pairs[static_cast<std::size_t>(i)].q;
    mr += pairs[static_cast<std::size_t>(i)].r;
  }
  mq *= 1.0 / static_cast<double>(subset.size());
  mr *= 1.0 / static_cast<double>(subset.size());
  double qr = 0.0, qq = 0.0;
  for (const int i : subset) {
    const cv::Point2d dq = pairs[static_cast<std::size_t>(i)].q - mq, dr = pairs[static_cast<std::size_t>(i)].r - mr;
    qr += dq.dot(dr);
    qq += dq.dot(dq);
  }
  if (!(qq > 1e-9) || !std::isfinite(qr) || !std::isfinite(mr.x + mr.y + mq.x + mq.y)) return fit;
  fit.found = true;
  fit.model.scale = qr / qq;
  fit.model.shift = mr - fit.model.scale * mq;
  return fit;
}

bool scaleAllowed(double scale, double min_scale) { return scale >= min_scale && scale <= 1.0 / min_scale; }

}  // namespace

ShiftScaleFit fitShiftScaleLeastSquares(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                                        const std::vector<FeatureMatch>& matches, const std::vector<int>& subset) {
  std::vector<PointPair> pairs;
  pairs.reserve(matches.size());
  for (const FeatureMatch& m : matches) pairs.push_back(pairOf(query_points, reference_points, m));
  return leastSquares(pairs, subset);
}

ShiftScaleFit fitShiftScaleRansac(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                                  const std::vector<FeatureMatch>& matches, const ShiftScaleConfig& config) {
  ShiftScaleFit best;
  const int n = static_cast<int>(matches.size());
  if (n < 2) return best;
  std::vector<PointPair> pairs;
  pairs.reserve(matches.size());
  for (const FeatureMatch& m : matches) pairs.push_back(pairOf(query_points, reference_points, m));

  cv::RNG rng(0x5eed5ca1eULL);
  double best_cost = std::numeric_limits<double>::infinity();
  const double min_sample2 = config.min_sample_px * config.min_sample_px;
  int needed = config.max_iterations;
  for (int draw = 0; draw < needed && draw < config.max_iterations; ++draw) {
    ++best.draws;
    const int a = rng.uniform(0, n), b = rng.uniform(0, n);
    if (a == b) continue;
    const cv::Point2d dq = pairs[static_cast<std::size_t>(a)].q - pairs[static_cast<std::size_t>(b)].q;
    if (dq.dot(dq) < min_sample2) continue;
    const ShiftScaleFit hypothesis = leastSquares(pairs, {a, b});
    if (!hypothesis.found || !scaleAllowed(hypothesis.model.scale, config.min_scale)) continue;
    Score score = scoreOf(pairs, hypothesis.model, config.threshold_px);
    if (score.cost >= best_cost) continue;
    best_cost = score.cost;
    best.found = true;
    best.model = hypothesis.model;
    best.inliers = std::move(score.inliers);
    // Adaptive stopping: enough draws that a sample of two inliers was drawn with `confidence`.
    const double w = static_cast<double>(best.inliers.size()) / n, p_good = w * w;
    if (p_good >= 1.0) {
      needed = draw + 1;
    } else if (p_good > 0.0) {
      const double k = std::log1p(-config.confidence) / std::log1p(-p_good);
      needed = static_cast<int>(std::min<double>(config.max_iterations, std::ceil(k)));
    }
  }
  if (!best.found) return best;
  // Refit to the consensus while the cost falls (a few rounds at most).
  for (int round = 0; round < 5; ++round) {
    const ShiftScaleFit refit = leastSquares(pairs, best.inliers);
    if (!refit.found || !scaleAllowed(refit.model.scale, config.min_scale)) break;
    Score score = scoreOf(pairs, refit.model, config.threshold_px);
    if (score.cost >= best_cost) break;
    best_cost = score.cost;
    best.model = refit.model;
    best.inliers = std::move(score.inliers);
  }
  return best;
}

}  // namespace ffi::vision
