#pragma once
// The same features in another order (a lossless change): RANSAC draws its samples in the matches'
// order, so a score measured in several orders of one side's keypoints shows its noise floor
// (docs/vision.md, "How much of that is noise"). Order 0: as extracted.

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "ffi/vision/image_features.hpp"

namespace ffi::test {

inline vision::ImageFeatures reordered(const vision::ImageFeatures& f, unsigned order) {
  if (order == 0) return f;
  std::vector<int> index(f.size());
  std::iota(index.begin(), index.end(), 0);
  std::mt19937 rng(order);
  std::shuffle(index.begin(), index.end(), rng);
  vision::ImageFeatures out;
  out.image_size = f.image_size;
  out.kind = f.kind;
  out.descriptors.create(f.descriptors.rows, f.descriptors.cols, f.descriptors.type());
  for (std::size_t i = 0; i < index.size(); ++i) {
    const int from = index[i];
    out.keypoints.push_back(f.keypoints[static_cast<std::size_t>(from)]);
    out.scores.push_back(f.scores[static_cast<std::size_t>(from)]);
    f.descriptors.row(from).copyTo(out.descriptors.row(static_cast<int>(i)));
  }
  return out;
}

}  // namespace ffi::test
