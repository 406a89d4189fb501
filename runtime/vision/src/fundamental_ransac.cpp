#include "ffi/vision/fundamental_ransac.hpp"

#include <Eigen/Dense>

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace ffi::vision {

namespace {

constexpr int kSample = 7;       // matches per hypothesis (the seven-point algorithm)
constexpr int kCheckEvery = 16;  // the bail-out test runs after every this many matches scored

// One match in normalised coordinates: r = (rx, ry) in the reference image, q = (qx, qy) in the query.
struct NormalisedPair {
  double rx, ry, qx, qy;
};

// Hartley's normalisation of one image's points: centroid to the origin, mean distance sqrt 2.
// Non-finite points are left out of the centroid (they are never inliers).
struct Normalisation {
  double cx = 0.0, cy = 0.0, scale = 1.0;
  double x(double px) const { return scale * (px - cx); }
  double y(double py) const { return scale * (py - cy); }
  Eigen::Matrix3d T() const {
    Eigen::Matrix3d t;
    t << scale, 0.0, -scale * cx, 0.0, scale, -scale * cy, 0.0, 0.0, 1.0;
    return t;
  }
};

template <class PointOf>
Normalisation normalisationOf(std::size_t n, PointOf point) {
  Normalisation out;
  double sx = 0.0, sy = 0.0;
  std::size_t finite = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point2f p = point(i);
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    sx += p.x;
    sy += p.y;
    ++finite;
  }
  if (finite == 0) return out;
  out.cx = sx / static_cast<double>(finite);
  out.cy = sy / static_cast<double>(finite);
  double spread = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point2f p = point(i);
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    spread += std::hypot(p.x - out.cx, p.y - out.cy);
  }
  spread /= static_cast<double>(finite);
  if (spread > 1e-9) out.scale = std::sqrt(2.0) / spread;  // all at one point: left unscaled
  return out;
}

// Up to three fundamental matrices (normalised coordinates) through seven matches.
int sevenPoint(const std::vector<NormalisedPair>& pairs, const std::array<int, kSample>& sample, std::array<Eigen::Matrix3d, 3>& out) {
  // A^T, 9 x 7: column j is the row of match j, q^T F r = 0 with F row-major.
  Eigen::Matrix<double, 9, kSample> At;
  for (int j = 0; j < kSample; ++j) {
    const NormalisedPair& p = pairs[static_cast<std::size_t>(sample[static_cast<std::size_t>(j)])];
    At.col(j) << p.qx * p.rx, p.qx * p.ry, p.qx, p.qy * p.rx, p.qy * p.ry, p.qy, p.rx, p.ry, 1.0;
  }
  // The last two columns of Q are orthogonal to the range of A^T: A's null space (whatever A's rank).
  const Eigen::Matrix<double, 9, 9> Q = Eigen::HouseholderQR<Eigen::Matrix<double, 9, kSample>>(At).householderQ();
  const Eigen::Matrix<double, 9, 1> f1 = Q.col(7), f2 = Q.col(8);
  const auto matrixOf = [](const Eigen::Matrix<double, 9, 1>& f) {
    Eigen::Matrix3d F;
    F << f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7), f(8);
    return F;
  };
  const Eigen::Matrix3d F1 = matrixOf(f1), F2 = matrixOf(f2);
  // det(F2 + a (F1 - F2)) = c3 a^3 + c2 a^2 + c1 a + c0, from its values at a = 0, 1, -1, 2.
  const auto det = [&](double a) { return (F2 + a * (F1 - F2)).determinant(); };
  const double d0 = det(0.0), d1 = det(1.0), dm1 = det(-1.0), d2 = det(2.0);
  const double c0 = d0, c2 = 0.5 * (d1 + dm1) - d0, odd = 0.5 * (d1 - dm1);  // odd = c3 + c1
  const double c3 = (d2 - 4.0 * c2 - c0 - 2.0 * odd) / 6.0, c1 = odd - c3;   // d2 = 8 c3 + 4 c2 + 2 c1 + c0
  cv::Mat roots;
  const int real = cv::solveCubic(cv::Vec4d(c3, c2, c1, c0), roots);
  if (real < 0) {  // every a is a root (every determinant exactly 0, e.g. all seven at one point): both ends
    out[0] = F1;
    out[1] = F2;
    return 2;
  }
  int n = 0;
  for (int k = 0; k < real && n < 3; ++k) {
    const double a = roots.at<double>(k);
    if (std::isfinite(a)) out[static_cast<std::size_t>(n++)] = F2 + a * (F1 - F2);
  }
  return n;
}

// OpenCV's classic RANSAC's stopping rule (RANSACUpdateNumIters): enough draws that a sample of inliers
// was drawn with `confidence`, given the best inlier ratio so far.
int drawsNeeded(double confidence, double inlier_ratio, int cap) {
  const double num = std::log(std::max(1.0 - confidence, 1e-300));
  const double all_inliers = std::pow(inlier_ratio, kSample);
  if (all_inliers >= 1.0) return 0;
  const double denom = std::log1p(-all_inliers);
  if (!(denom < 0.0) || -num >= static_cast<double>(cap) * -denom) return cap;
  return static_cast<int>(std::lround(num / denom));
}

}  // namespace

FundamentalFit fitFundamentalRansac(const std::vector<cv::Point2f>& query_points, const std::vector<cv::Point2f>& reference_points,
                                    const std::vector<FeatureMatch>& matches, const FundamentalRansacConfig& config) {
  FundamentalFit fit;
  const int n = static_cast<int>(matches.size());
  if (n < kSample + 1) return fit;
  const auto q = [&](std::size_t i) { return query_points[static_cast<std::size_t>(matches[i].query)]; };
  const auto r = [&](std::size_t i) { return reference_points[static_cast<std::size_t>(matches[i].reference)]; };
  const Normalisation nq = normalisationOf(matches.size(), q), nr = normalisationOf(matches.size(), r);
  std::vector<NormalisedPair> pairs(matches.size());
  for (std::size_t i = 0; i < matches.size(); ++i) pairs[i] = {nr.x(r(i).x), nr.y(r(i).y), nq.x(q(i).x), nq.y(q(i).y)};
  // An inlier's distance from its epipolar line is at most threshold_px in each image, in that image's units.
  const double tq2 = std::pow(config.threshold_px * nq.scale, 2), tr2 = std::pow(config.threshold_px * nr.scale, 2);

  cv::RNG rng(0x5eed5eedULL);
  std::vector<int> order(matches.size());  // the scoring order of the bail-out test
  std::iota(order.begin(), order.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(rng.uniform(0, i + 1))]);

  const auto isInlier = [&](const Eigen::Matrix3d& F, const NormalisedPair& p) {
    // Epipolar line of r in the query image, of q in the reference image; the residual q^T F r is shared.
    const double la = F(0, 0) * p.rx + F(0, 1) * p.ry + F(0, 2);
    const double lb = F(1, 0) * p.rx + F(1, 1) * p.ry + F(1, 2);
    const double lc = F(2, 0) * p.rx + F(2, 1) * p.ry + F(2, 2);
    const double e = p.qx * la + p.qy * lb + lc;
    const double ma = F(0, 0) * p.qx + F(1, 0) * p.qy + F(2, 0);
    const double mb = F(0, 1) * p.qx + F(1, 1) * p.qy + F(2, 1);
    const double e2 = e * e, lq = la * la + lb * lb, lr = ma * ma + mb * mb;
    return lq > 0.0 && lr > 0.0 && e2 <= tq2 * lq && e2 <= tr2 * lr;  // no line (0, 0) or NaN: not an inlier
  };

  int best = kSample;  // a hypothesis must have more inliers than its own sample
  Eigen::Matrix3d best_F = Eigen::Matrix3d::Zero();
  int needed = config.max_iterations;
  std::array<Eigen::Matrix3d, 3> hypotheses;
  for (int draw = 0; draw < needed && draw < config.max_iterations; ++draw) {
    ++fit.draws;
    std::array<int, kSample> sample{};
    for (int j = 0; j < kSample; ++j) {
      int pick = 0;
      do {
        pick = rng.uniform(0, n);
      } while (std::find(sample.begin(), sample.begin() + j, pick) != sample.begin() + j);
      sample[static_cast<std::size_t>(j)] = pick;
    }
    const int count = sevenPoint(pairs, sample, hypotheses);
    for (int h = 0; h < count; ++h) {
      const Eigen::Matrix3d& F = hypotheses[static_cast<std::size_t>(h)];
      if (!F.allFinite()) continue;
      const double ratio = static_cast<double>(best) / n;
      int inliers = 0, scored = 0;
      bool dropped = false;
      for (const int i : order) {
        inliers += isInlier(F, pairs[static_cast<std::size_t>(i)]) ? 1 : 0;
        ++scored;
        if (inliers + (n - scored) <= best) {  // cannot beat the best any more
          dropped = true;
          break;
        }
        if (config.bailout_sigmas > 0.0 && scored % kCheckEvery == 0) {
          const double expected = scored * ratio, spread = std::sqrt(scored * ratio * (1.0 - ratio));
          if (inliers < expected - config.bailout_sigmas * spread) {
            dropped = true;
            break;
          }
        }
      }
      fit.scored += scored;
      if (dropped || inliers <= best) continue;
      best = inliers;
      best_F = F;
      fit.found = true;
      needed = drawsNeeded(config.confidence, static_cast<double>(best) / n, config.max_iterations);
    }
  }
  if (!fit.found) return fit;
  for (int i = 0; i < n; ++i) {
    if (isInlier(best_F, pairs[static_cast<std::size_t>(i)])) fit.inliers.push_back(i);
  }
  const Eigen::Matrix3d F = nq.T().transpose() * best_F * nr.T();  // back to pixels: q^T Tq^T Fn Tr r = 0
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) fit.F(i, j) = F(i, j);
  }
  return fit;
}

}  // namespace ffi::vision
