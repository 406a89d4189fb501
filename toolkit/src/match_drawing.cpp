#include "match_drawing.hpp"

#include <opencv2/imgproc.hpp>

#include <cstdio>

namespace ffi::toolkit {

namespace {

cv::Mat toBgr(const cv::Mat& image) {
  cv::Mat bgr;
  if (image.channels() == 1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  } else {
    bgr = image.clone();
  }
  return bgr;
}

}  // namespace

cv::Mat drawMatches(const cv::Mat& reference, const vision::ImageFeatures& reference_features, const cv::Mat& query,
                    const vision::ImageFeatures& query_features, const vision::PairFlow& result) {
  const cv::Mat r = toBgr(reference), q = toBgr(query);
  const int height = std::max(r.rows, q.rows);
  cv::Mat canvas(height + 40, r.cols + q.cols, CV_8UC3, cv::Scalar(30, 30, 30));
  r.copyTo(canvas(cv::Rect(0, 0, r.cols, r.rows)));
  q.copyTo(canvas(cv::Rect(r.cols, 0, q.cols, q.rows)));
  for (const auto& p : reference_features.keypoints) cv::circle(canvas, p, 2, cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
  for (const auto& p : query_features.keypoints) {
    cv::circle(canvas, p + cv::Point2f(static_cast<float>(r.cols), 0.f), 2, cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
  }
  for (int k : result.inliers) {
    const auto& m = result.matches[static_cast<std::size_t>(k)];
    const cv::Point2f a = reference_features.keypoints[static_cast<std::size_t>(m.reference)];
    const cv::Point2f b = query_features.keypoints[static_cast<std::size_t>(m.query)] + cv::Point2f(static_cast<float>(r.cols), 0.f);
    // Colour by the sign of this match's displacement: green turns left (u_r.x > u_q.x), red right.
    const float dx = a.x - (b.x - static_cast<float>(r.cols));
    const cv::Scalar colour = dx >= 0 ? cv::Scalar(80, 220, 80) : cv::Scalar(80, 80, 230);
    cv::line(canvas, a, b, colour, 1, cv::LINE_AA);
  }
  char text[200];
  if (result.flow.valid) {
    std::snprintf(text, sizeof text, "reference | query    f(q|r) = %.1f px (mean %.1f, median %.1f)   %d inliers of %d matches",
                  result.value, result.flow.mean, result.flow.median, result.flow.inliers, result.flow.matches);
  } else {
    std::snprintf(text, sizeof text, "reference | query    no flow: %d inliers of %d matches", result.flow.inliers,
                  result.flow.matches);
  }
  cv::putText(canvas, text, cv::Point(10, height + 27), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(240, 240, 240), 1, cv::LINE_AA);
  return canvas;
}

}  // namespace ffi::toolkit
