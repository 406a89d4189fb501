#include "ffi/vision/feature_matcher.hpp"

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>

#include <algorithm>
#include <limits>

#include "ffi/vision/vision_error.hpp"

namespace ffi::vision {

namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::vector<FeatureMatch> matchFloat(const cv::Mat& q, const cv::Mat& r, float min_cosine) {
  const cv::Mat qc = q.isContinuous() ? q : q.clone();
  const cv::Mat rc = r.isContinuous() ? r : r.clone();
  const Eigen::Map<const RowMatrix> a(qc.ptr<float>(), qc.rows, qc.cols);
  const Eigen::Map<const RowMatrix> b(rc.ptr<float>(), rc.rows, rc.cols);
  RowMatrix similarity(qc.rows, rc.rows);
  similarity.noalias() = a * b.transpose();  // cosine similarity: rows are unit vectors

  // Best reference per query row, and best query per reference column, in one pass over the matrix.
  // Both keep the first of equal scores (strictly greater wins). The loops are written as selects,
  // not branches, so that the compiler vectorises them: the same result, a fraction of the time.
  const int n = rc.rows;
  std::vector<int> best_ref(static_cast<std::size_t>(qc.rows), -1);
  std::vector<int> best_query(static_cast<std::size_t>(n), -1);
  std::vector<float> best_query_score(static_cast<std::size_t>(n), -std::numeric_limits<float>::infinity());
  constexpr int kLanes = 16;
  for (int i = 0; i < qc.rows; ++i) {
    const float* row = similarity.data() + static_cast<std::ptrdiff_t>(i) * n;
    float* column_best = best_query_score.data();
    int* column_arg = best_query.data();
    for (int j = 0; j < n; ++j) {
      const bool better = row[j] > column_best[j];
      column_best[j] = better ? row[j] : column_best[j];
      column_arg[j] = better ? i : column_arg[j];
    }
    float lanes[kLanes];
    std::fill(lanes, lanes + kLanes, -std::numeric_limits<float>::infinity());
    int j = 0;
    for (; j + kLanes <= n; j += kLanes) {
      for (int k = 0; k < kLanes; ++k) lanes[k] = row[j + k] > lanes[k] ? row[j + k] : lanes[k];
    }
    float best = -std::numeric_limits<float>::infinity();
    for (; j < n; ++j) best = row[j] > best ? row[j] : best;
    for (const float lane : lanes) best = lane > best ? lane : best;
    if (best > -std::numeric_limits<float>::infinity()) {
      best_ref[i] = static_cast<int>(std::find(row, row + n, best) - row);  // the first of the best
    }
  }
  std::vector<FeatureMatch> matches;
  for (int i = 0; i < qc.rows; ++i) {
    const int j = best_ref[i];
    if (j < 0 || best_query[j] != i) continue;
    const float s = similarity(i, j);
    if (s > min_cosine) matches.push_back({i, j, s});
  }
  return matches;
}

std::vector<FeatureMatch> matchBinary(const cv::Mat& q, const cv::Mat& r, int max_hamming) {
  std::vector<int> best_ref(static_cast<std::size_t>(q.rows), -1), best_ref_d(static_cast<std::size_t>(q.rows), std::numeric_limits<int>::max());
  std::vector<int> best_query(static_cast<std::size_t>(r.rows), -1), best_query_d(static_cast<std::size_t>(r.rows), std::numeric_limits<int>::max());
  for (int i = 0; i < q.rows; ++i) {
    const uchar* a = q.ptr<uchar>(i);
    for (int j = 0; j < r.rows; ++j) {
      const int d = cv::hal::normHamming(a, r.ptr<uchar>(j), q.cols);
      if (d < best_ref_d[i]) {
        best_ref_d[i] = d;
        best_ref[i] = j;
      }
      if (d < best_query_d[j]) {
        best_query_d[j] = d;
        best_query[j] = i;
      }
    }
  }
  std::vector<FeatureMatch> matches;
  for (int i = 0; i < q.rows; ++i) {
    const int j = best_ref[i];
    if (j >= 0 && best_query[j] == i && best_ref_d[i] <= max_hamming) {
      matches.push_back({i, j, static_cast<float>(best_ref_d[i])});
    }
  }
  return matches;
}

}  // namespace

FeatureMatcher::FeatureMatcher(MatcherConfig config) : config_(config) {}

std::vector<FeatureMatch> FeatureMatcher::match(const ImageFeatures& query, const ImageFeatures& reference) const {
  if (query.empty() || reference.empty()) return {};
  if (query.kind != reference.kind || query.descriptors.cols != reference.descriptors.cols ||
      query.descriptors.type() != reference.descriptors.type()) {
    throw VisionError("cannot match features of different kinds (for example XFeat against ORB): the map and the "
                      "live extractor must be the same backend");
  }
  if (static_cast<std::size_t>(query.descriptors.rows) != query.size() ||
      static_cast<std::size_t>(reference.descriptors.rows) != reference.size()) {
    throw VisionError("feature set has a different number of keypoints and descriptors");
  }
  return query.kind == DescriptorKind::Float ? matchFloat(query.descriptors, reference.descriptors, config_.min_cosine)
                                             : matchBinary(query.descriptors, reference.descriptors, config_.max_hamming);
}

}  // namespace ffi::vision
