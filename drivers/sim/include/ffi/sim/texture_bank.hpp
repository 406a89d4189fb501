#pragma once
// The world's textures: generated from a seed (rich in corners and edges, like real scenes) or loaded
// from image files. Each texture image covers `tile_m` metres and repeats.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "ffi/sim/world.hpp"

namespace ffi::sim {

struct Texture {
  cv::Mat image;            // CV_8UC3 BGR
  double pixels_per_m = 1.0;
};

class TextureBank {
 public:
  // Throws WorldError for an image file that cannot be read.
  explicit TextureBank(const World& world);
  int index(const std::string& name) const;  // -1 when unknown
  const Texture& at(int index) const { return textures_[static_cast<std::size_t>(index)]; }
  std::size_t size() const { return textures_.size(); }

 private:
  std::vector<std::string> names_;
  std::vector<Texture> textures_;
};

// One procedural texture (exposed for tests and for ffi-sim).
cv::Mat generateTexture(const TextureSpec& spec, int size = 512);

}  // namespace ffi::sim
