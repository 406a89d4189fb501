#pragma once
// The GRIEF Michigan seasonal images in the shared data (datasets/grief_michigan: 5 places x 12 months,
// 1024x384) and their ground-truth angles, for the benchmark programs that score flow accuracy on them.

#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "shared_data.hpp"

namespace ffi::test::michigan {

inline constexpr int kPlaces = 5, kMonths = 12;

inline std::filesystem::path datasetDir() { return sharedDir() / "datasets" / "grief_michigan"; }

// angles[place][month]: x_in_month_j = x_in_month_1 + angles[place][j] (the dataset's README).
inline std::array<std::array<double, kMonths>, kPlaces> readAngles() {
  std::array<std::array<double, kMonths>, kPlaces> angles{};
  std::ifstream in(datasetDir() / "ground_truth" / "angles.txt");
  if (!in) throw std::runtime_error("cannot read " + (datasetDir() / "ground_truth" / "angles.txt").string() + ": set FFI_SHARED_DIR");
  std::string line;
  for (int p = 0; p < kPlaces && std::getline(in, line); ++p) {
    std::istringstream row(line);
    for (int m = 0; m < kMonths; ++m) row >> angles[p][m];
  }
  return angles;
}

// The image of `place` in `month` (both 0-based), in colour; throws when it cannot be read.
inline cv::Mat image(int place, int month) {
  char name[32];  // room for any two ints: -Wformat-truncation
  std::snprintf(name, sizeof name, "%02d%02d.png", month + 1, place + 1);
  const auto file = datasetDir() / "images" / name;
  cv::Mat out = cv::imread(file.string(), cv::IMREAD_COLOR);
  if (out.empty()) throw std::runtime_error("cannot read " + file.string());
  return out;
}

}  // namespace ffi::test::michigan
