#pragma once
// Textured test images with known geometry: a random "scene" of rectangles, ellipses and noise, and
// crops and zooms of it.

#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <random>

namespace ffi::test {

inline cv::Mat texturedScene(cv::Size size, unsigned seed) {
  std::mt19937 rng(seed);
  cv::Mat scene(size, CV_8UC3, cv::Scalar(128, 128, 128));
  std::uniform_int_distribution<int> x(0, size.width - 1), y(0, size.height - 1), c(0, 255), r(4, 40);
  for (int i = 0; i < 700; ++i) {
    const cv::Point p(x(rng), y(rng));
    const cv::Scalar colour(c(rng), c(rng), c(rng));
    if (i % 3 == 0) {
      cv::rectangle(scene, p, p + cv::Point(r(rng), r(rng)), colour, cv::FILLED);
    } else if (i % 3 == 1) {
      cv::ellipse(scene, p, cv::Size(r(rng), r(rng)), c(rng), 0, 360, colour, cv::FILLED);
    } else {
      cv::line(scene, p, p + cv::Point(r(rng) - 20, r(rng) - 20), colour, 2);
    }
  }
  cv::Mat noise(size, CV_8UC3);
  // Its own generator, seeded from `seed`: the scene must not depend on what else drew from cv::theRNG().
  cv::RNG noise_rng(0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(seed));
  noise_rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(6));
  scene += noise;
  cv::GaussianBlur(scene, scene, cv::Size(3, 3), 0.7);
  return scene;
}

// The window of `scene` at x = x0 (the camera turned so that the view moved right by x0 pixels).
inline cv::Mat window(const cv::Mat& scene, int x0, cv::Size size = {640, 480}) {
  return scene(cv::Rect(x0, (scene.rows - size.height) / 2, size.width, size.height)).clone();
}

// A zoom about the image centre by `factor` (> 1: closer to the scene).
inline cv::Mat zoom(const cv::Mat& image, double factor) {
  const cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(image.cols / 2.f, image.rows / 2.f), 0.0, factor);
  cv::Mat out;
  cv::warpAffine(image, out, m, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

}  // namespace ffi::test
