#include "ffi/vision/feature_flow.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace ffi::vision {

namespace {

double medianOf(std::vector<double> values) {
  const std::size_t n = values.size();
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n / 2), values.end());
  const double upper = values[n / 2];
  if (n % 2) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n / 2)));
}

// Peak of the histogram (ties: the bin nearest zero), refined by the mean of the values near it.
double histogramMode(const std::vector<double>& values, double bin, double window) {
  std::map<long, int> counts;
  for (double v : values) ++counts[std::lround(std::floor(v / bin))];
  long peak = 0;
  int best = -1;
  for (const auto& [index, count] : counts) {
    const bool nearer_zero = std::abs((index + 0.5) * bin) < std::abs((peak + 0.5) * bin);
    if (count > best || (count == best && nearer_zero)) {
      best = count;
      peak = index;
    }
  }
  const double centre = (peak + 0.5) * bin;
  double sum = 0.0;
  int n = 0;
  for (double v : values) {
    if (std::abs(v - centre) <= window) {
      sum += v;
      ++n;
    }
  }
  return n ? sum / n : centre;
}

double spread(const std::vector<cv::Point2f>& points) {
  cv::Point2d c(0, 0);
  for (const auto& p : points) c += cv::Point2d(p);
  c *= 1.0 / static_cast<double>(points.size());
  double sum = 0.0;
  for (const auto& p : points) sum += std::hypot(p.x - c.x, p.y - c.y);
  return sum / static_cast<double>(points.size());
}

}  // namespace

FeatureFlow computeFeatureFlow(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                               const std::vector<FeatureMatch>& matches, const std::vector<int>& inliers,
                               const FlowConfig& config) {
  FeatureFlow flow;
  flow.matches = static_cast<int>(matches.size());
  flow.inliers = static_cast<int>(inliers.size());
  if (flow.inliers < std::max(config.min_inliers, 1)) return flow;

  std::vector<double> dx;
  std::vector<cv::Point2f> q, r;
  dx.reserve(inliers.size());
  double displacement = 0.0;
  for (int k : inliers) {
    const FeatureMatch& m = matches[static_cast<std::size_t>(k)];
    const cv::Point2f& uq = query_points[static_cast<std::size_t>(m.query)];
    const cv::Point2f& ur = reference_points[static_cast<std::size_t>(m.reference)];
    dx.push_back(static_cast<double>(ur.x) - uq.x);
    displacement += std::hypot(static_cast<double>(ur.x) - uq.x, static_cast<double>(ur.y) - uq.y);
    q.push_back(uq);
    r.push_back(ur);
  }
  flow.valid = true;
  flow.mean = std::accumulate(dx.begin(), dx.end(), 0.0) / static_cast<double>(dx.size());
  flow.median = medianOf(dx);
  flow.mean_displacement = displacement / static_cast<double>(dx.size());
  flow.mode = histogramMode(dx, config.histogram_bin_px, config.mode_window_px);
  const double sr = spread(r);
  flow.scale_ratio = sr > 1e-9 ? spread(q) / sr : 1.0;
  return flow;
}

}  // namespace ffi::vision
