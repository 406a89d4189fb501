#pragma once
// Mutual-nearest-neighbour matching: cosine similarity for float descriptors (one matrix product for
// the whole similarity matrix), Hamming distance with cross-check for binary ones.

#include <vector>

#include "ffi/vision/image_features.hpp"

namespace ffi::vision {

struct MatcherConfig {
  // Float descriptors: keep mutual nearest neighbours above this cosine similarity. XFeat's reference uses
  // 0.82; 0.75 keeps more true matches across seasons (Michigan: 87.9 % vs 83.9 % within 15 px).
  float min_cosine = 0.75f;
  int max_hamming = 64;      // binary descriptors: keep mutual nearest neighbours at or below this distance (bits)
};

struct FeatureMatch {
  int query = 0;        // index into the query features
  int reference = 0;    // index into the reference features
  float score = 0.f;    // cosine similarity, or Hamming distance for binary descriptors
};

class FeatureMatcher {
 public:
  explicit FeatureMatcher(MatcherConfig config = {});
  // Throws VisionError when the two sets' descriptors are of different kinds or lengths.
  std::vector<FeatureMatch> match(const ImageFeatures& query, const ImageFeatures& reference) const;
  const MatcherConfig& config() const { return config_; }

 private:
  MatcherConfig config_;
};

}  // namespace ffi::vision
