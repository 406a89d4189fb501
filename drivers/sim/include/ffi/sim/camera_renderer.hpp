#pragma once
// Pinhole camera by ray casting: one ray per image column against the vertical surfaces (perspective-
// correct texture mapping with bilinear filtering: a vertical surface has one depth per column), then
// floor and ceiling casting per pixel, sky where there is no ceiling. Lighting, noise and motion blur
// are applied last.

#include <opencv2/core.hpp>

#include <random>

#include "ffi/sim/scene.hpp"

namespace ffi::sim {

struct CameraPose {
  double x = 0.0, y = 0.0, z = 1.0;  // optical centre in the world (m)
  double yaw = 0.0;                  // optical axis heading (rad)
};

struct RenderEffects {
  double noise_sigma = 0.0;  // grey levels
  double blur_px = 0.0;      // horizontal motion blur length
  unsigned noise_seed = 0;
  Lighting lighting;
};

class CameraRenderer {
 public:
  CameraRenderer(const World& world, const TextureBank& textures);
  // Renders BGR 8-bit at the world's camera size.
  cv::Mat render(const Scene& scene, const CameraPose& pose, const RenderEffects& effects) const;

 private:
  const World& world_;
  const TextureBank& textures_;
  int floor_texture_ = -1, ceiling_texture_ = -1;
  std::vector<double> column_offset_;  // ray angle offset of each column (rad, left positive)
  static constexpr unsigned kNoiseMargin = 97;
  mutable cv::Mat noise_field_;        // CV_16SC3 Gaussian noise, (H + margin) x (W + margin)
  mutable double noise_sigma_ = 0.0;
};

}  // namespace ffi::sim
