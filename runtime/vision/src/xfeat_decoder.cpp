#include "ffi/vision/xfeat_decoder.hpp"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace ffi::vision {

namespace {

// Dense keypoint probability map S (H x W): softmax over the 65 channels of each 8x8 cell, dustbin
// dropped, channel dy * 8 + dx written to pixel (8y + dy, 8x + dx).
cv::Mat keypointProbabilities(const float* logits, int hc, int wc) {
  const int cells = hc * wc;
  cv::Mat s(hc * 8, wc * 8, CV_32F);
  // Rows of cells are independent: in parallel stripes, the same values.
  cv::parallel_for_(cv::Range(0, hc), [&](const cv::Range& rows) {
    std::vector<float> e(65);
    for (int y = rows.start; y < rows.end; ++y) {
      for (int x = 0; x < wc; ++x) {
        const int cell = y * wc + x;
        float top = logits[cell];
        for (int c = 1; c < 65; ++c) top = std::max(top, logits[c * cells + cell]);
        float sum = 0.f;
        for (int c = 0; c < 65; ++c) sum += e[c] = std::exp(logits[c * cells + cell] - top);
        const float inv = 1.f / sum;
        for (int dy = 0; dy < 8; ++dy) {
          float* row = s.ptr<float>(y * 8 + dy) + x * 8;
          for (int dx = 0; dx < 8; ++dx) row[dx] = e[dy * 8 + dx] * inv;
        }
      }
    }
  });
  return s;
}

// Map coordinate of input pixel p for grid_sample(align_corners = false) after x -> 2x/(W-1) - 1.
inline float mapCoord(float p, int input_extent, int map_extent) {
  return p * static_cast<float>(map_extent) / static_cast<float>(input_extent - 1) - 0.5f;
}

float bilinear(const float* plane, int h, int w, float mx, float my) {
  const int x0 = static_cast<int>(std::floor(mx)), y0 = static_cast<int>(std::floor(my));
  const float fx = mx - x0, fy = my - y0;
  float value = 0.f;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 2; ++i) {
      const int xi = x0 + i, yj = y0 + j;
      if (xi < 0 || yj < 0 || xi >= w || yj >= h) continue;  // zero padding
      value += plane[yj * w + xi] * (i ? fx : 1.f - fx) * (j ? fy : 1.f - fy);
    }
  }
  return value;
}

// Cubic convolution weights (A = -0.75, as PyTorch's bicubic grid_sample).
void cubicWeights(float t, float w[4]) {
  constexpr float a = -0.75f;
  const auto near = [](float x) { return ((a + 2.f) * x - (a + 3.f)) * x * x + 1.f; };
  const auto far = [](float x) { return ((a * x - 5.f * a) * x + 8.f * a) * x - 4.f * a; };
  w[0] = far(t + 1.f);
  w[1] = near(t);
  w[2] = near(1.f - t);
  w[3] = far(2.f - t);
}

}  // namespace

XFeatKeypoints decodeXFeat(const cv::Mat& feats, const cv::Mat& keypoint_logits, const cv::Mat& heatmap,
                           cv::Size input_size, const XFeatDecodeConfig& config) {
  const int hc = input_size.height / 8, wc = input_size.width / 8, cells = hc * wc;
  const auto expect = [&](const cv::Mat& m, int channels, const char* name) {
    if (m.dims != 4 || m.size[0] != 1 || m.size[1] != channels || m.size[2] != hc || m.size[3] != wc || m.type() != CV_32F) {
      throw std::invalid_argument(std::string("XFeat output '") + name + "' does not have shape [1, " +
                                  std::to_string(channels) + ", " + std::to_string(hc) + ", " + std::to_string(wc) + "]");
    }
  };
  expect(feats, 64, "output_feats");
  expect(keypoint_logits, 65, "output_keypoints");
  expect(heatmap, 1, "output_heatmap");

  // 1. Keypoint heatmap; 2. 5x5 non-maximum suppression with a threshold.
  const cv::Mat s = keypointProbabilities(keypoint_logits.ptr<float>(), hc, wc);
  cv::Mat local_max;
  cv::dilate(s, local_max, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(config.nms_size, config.nms_size)));
  const cv::Rect region = config.valid_region.area() > 0 ? config.valid_region & cv::Rect(cv::Point(), input_size)
                                                         : cv::Rect(cv::Point(), input_size);
  const float* h = heatmap.ptr<float>();
  std::vector<cv::Point2f> candidates;
  std::vector<float> scores;
  for (int y = region.y; y < region.y + region.height; ++y) {
    const float* sr = s.ptr<float>(y);
    const float* mr = local_max.ptr<float>(y);
    for (int x = region.x; x < region.x + region.width; ++x) {
      if (sr[x] <= config.detection_threshold || sr[x] < mr[x]) continue;
      if (x == 0 && y == 0) continue;  // the reference drops (0, 0), its padding value
      // 3. Score = S(p) * H(p), H sampled bilinearly.
      const float hp = bilinear(h, hc, wc, mapCoord(static_cast<float>(x), input_size.width, wc),
                                mapCoord(static_cast<float>(y), input_size.height, hc));
      const float score = sr[x] * hp;
      if (score <= 0.f) continue;
      candidates.emplace_back(static_cast<float>(x), static_cast<float>(y));
      scores.push_back(score);
    }
  }
  std::vector<int> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  const auto keep = std::min<std::size_t>(order.size(), static_cast<std::size_t>(std::max(config.top_k, 0)));
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep), order.end(),
                    [&](int a, int b) { return scores[a] > scores[b] || (scores[a] == scores[b] && a < b); });
  order.resize(keep);

  // 4. Descriptors: L2-normalise the dense map per cell, sample bicubically, normalise again.
  // Transposed to cell-major (cells x 64) so that sampling reads contiguous rows.
  const float* m = feats.ptr<float>();
  std::vector<float> unit(static_cast<std::size_t>(cells) * 64);
  for (int cell = 0; cell < cells; ++cell) {
    float* u = &unit[static_cast<std::size_t>(cell) * 64];
    float sq = 0.f;
    for (int c = 0; c < 64; ++c) {
      u[c] = m[c * cells + cell];
      sq += u[c] * u[c];
    }
    const float inv = 1.f / std::max(std::sqrt(sq), 1e-12f);
    for (int c = 0; c < 64; ++c) u[c] *= inv;
  }
  XFeatKeypoints out;
  out.descriptors.create(static_cast<int>(keep), 64, CV_32F);
  out.points.reserve(keep);
  out.scores.reserve(keep);
  for (std::size_t k = 0; k < keep; ++k) {
    const cv::Point2f p = candidates[order[k]];
    out.points.push_back(p);
    out.scores.push_back(scores[order[k]]);
    const float mx = mapCoord(p.x, input_size.width, wc), my = mapCoord(p.y, input_size.height, hc);
    const int x0 = static_cast<int>(std::floor(mx)), y0 = static_cast<int>(std::floor(my));
    float wx[4], wy[4];
    cubicWeights(mx - x0, wx);
    cubicWeights(my - y0, wy);
    float* d = out.descriptors.ptr<float>(static_cast<int>(k));
    std::fill(d, d + 64, 0.f);
    for (int j = 0; j < 4; ++j) {
      const int yy = y0 - 1 + j;
      if (yy < 0 || yy >= hc) continue;
      for (int i = 0; i < 4; ++i) {
        const int xx = x0 - 1 + i;
        if (xx < 0 || xx >= wc) continue;
        const float* u = &unit[static_cast<std::size_t>(yy * wc + xx) * 64];
        const float w = wx[i] * wy[j];
        for (int c = 0; c < 64; ++c) d[c] += w * u[c];
      }
    }
    float sq = 0.f;
    for (int c = 0; c < 64; ++c) sq += d[c] * d[c];
    const float inv = 1.f / std::max(std::sqrt(sq), 1e-12f);
    for (int c = 0; c < 64; ++c) d[c] *= inv;
  }
  return out;
}

}  // namespace ffi::vision
