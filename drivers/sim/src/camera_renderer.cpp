#include "ffi/sim/camera_renderer.hpp"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace ffi::sim {

namespace {

// Bilinear sample with wrap-around of a BGR texture at texel coordinates (u, v).
inline cv::Vec3f sample(const cv::Mat& tex, double u, double v) {
  const int w = tex.cols, h = tex.rows;
  const double fu = std::floor(u), fv = std::floor(v);
  const float au = static_cast<float>(u - fu), av = static_cast<float>(v - fv);
  int x0 = static_cast<int>(fu) % w, y0 = static_cast<int>(fv) % h;
  if (x0 < 0) x0 += w;
  if (y0 < 0) y0 += h;
  const int x1 = x0 + 1 == w ? 0 : x0 + 1, y1 = y0 + 1 == h ? 0 : y0 + 1;
  const auto* r0 = tex.ptr<cv::Vec3b>(y0);
  const auto* r1 = tex.ptr<cv::Vec3b>(y1);
  cv::Vec3f out;
  for (int c = 0; c < 3; ++c) {
    const float top = r0[x0][c] + au * (r0[x1][c] - r0[x0][c]);
    const float bottom = r1[x0][c] + au * (r1[x1][c] - r1[x0][c]);
    out[c] = top + av * (bottom - top);
  }
  return out;
}

inline cv::Vec3b toPixel(const cv::Vec3f& v) {
  return {cv::saturate_cast<uchar>(v[0]), cv::saturate_cast<uchar>(v[1]), cv::saturate_cast<uchar>(v[2])};
}

}  // namespace

CameraRenderer::CameraRenderer(const World& world, const TextureBank& textures) : world_(world), textures_(textures) {
  floor_texture_ = world.floor_texture.empty() ? -1 : textures.index(world.floor_texture);
  ceiling_texture_ = world.ceiling_texture.empty() ? -1 : textures.index(world.ceiling_texture);
  const CameraSpec& c = world.camera;
  column_offset_.resize(static_cast<std::size_t>(c.width));
  for (int u = 0; u < c.width; ++u) column_offset_[static_cast<std::size_t>(u)] = std::atan2(c.cx - (u + 0.5), c.fx);
}

cv::Mat CameraRenderer::render(const Scene& scene, const CameraPose& pose, const RenderEffects& effects) const {
  const CameraSpec& c = world_.camera;
  const int W = c.width, H = c.height;
  cv::Mat columns(W, H, CV_8UC3);  // transposed: one row per image column, for cache-friendly writes
  const Vec2 origin{pose.x, pose.y};
  const double zc = pose.z;
  const cv::Vec3b sky = world_.sky_colour;
  // Columns are independent (each casts its own ray and writes its own row of `columns`), so they are
  // rendered in parallel stripes: the same pixels, about half the wall time on 2 cores. The rendering is
  // the world's work, not the robot's: the simulator charges only the loop's compute to simulated time.
  const auto renderColumns = [&](const cv::Range& range) {
    std::vector<SurfaceHit> hits;
    for (int u = range.start; u < range.end; ++u) {
      const double off = column_offset_[static_cast<std::size_t>(u)];
      const double angle = pose.yaw + off;
      const Vec2 dir{std::cos(angle), std::sin(angle)};
      const double cos_off = std::cos(off);
      auto* out = columns.ptr<cv::Vec3b>(u);
      const auto floorRow = [&](int v) {
        const double dv = v + 0.5 - c.cy;
        if (dv <= 0.0 || floor_texture_ < 0) {
          out[v] = cv::Vec3b(90, 90, 90);
          return;
        }
        const double t = c.fy * zc / dv / cos_off;
        const Texture& tex = textures_.at(floor_texture_);
        out[v] = toPixel(sample(tex.image, (origin.x + t * dir.x) * tex.pixels_per_m, (origin.y + t * dir.y) * tex.pixels_per_m));
      };
      const auto upperRow = [&](int v) {
        const double dv = c.cy - (v + 0.5);
        if (world_.ceiling_height > zc && ceiling_texture_ >= 0 && dv > 0.0) {
          const double t = c.fy * (world_.ceiling_height - zc) / dv / cos_off;
          const Texture& tex = textures_.at(ceiling_texture_);
          out[v] = toPixel(sample(tex.image, (origin.x + t * dir.x) * tex.pixels_per_m, (origin.y + t * dir.y) * tex.pixels_per_m));
        } else {
          // Sky: lighter towards the horizon.
          const float k = static_cast<float>(std::clamp(dv / c.cy, 0.0, 1.0));
          out[v] = cv::Vec3b(static_cast<uchar>(sky[0] * (0.8f + 0.2f * k)), static_cast<uchar>(sky[1] * (0.8f + 0.2f * k)),
                             static_cast<uchar>(std::min(255.f, sky[2] * (1.1f - 0.3f * k))));
        }
      };

      scene.castAll(origin, dir, hits);
      int limit = H;  // rows [limit, H) are decided
      for (const SurfaceHit& hit : hits) {
        if (limit <= 0) break;
        const double depth = hit.t * cos_off;
        const Surface& s = *hit.surface;
        const double top = std::clamp(c.cy - c.fy * (s.height - zc) / depth, -1e6, 1e6);
        const double bottom = std::clamp(c.cy + c.fy * zc / depth, -1e6, 1e6);
        const int v_top = std::max(0, static_cast<int>(std::ceil(top - 0.5)));
        const int v_bottom = std::min(limit, static_cast<int>(std::ceil(bottom - 0.5)));
        for (int v = std::max(v_bottom, 0); v < limit; ++v) floorRow(v);  // floor in front of this surface
        if (v_top < v_bottom) {
          const Texture& tex = textures_.at(s.texture);
          const double su = hit.s * tex.pixels_per_m;
          for (int v = v_top; v < v_bottom; ++v) {
            const double z = zc - (v + 0.5 - c.cy) * depth / c.fy;
            out[v] = toPixel(sample(tex.image, su, (s.height - z) * tex.pixels_per_m));
          }
        }
        limit = std::min(limit, std::max(v_top, 0));
      }
      for (int v = 0; v < limit; ++v) {
        if (v + 0.5 > c.cy) {
          floorRow(v);
        } else {
          upperRow(v);
        }
      }
    }
  };
  cv::parallel_for_(cv::Range(0, W), renderColumns, 8);
  cv::Mat image;
  cv::transpose(columns, image);

  if (effects.blur_px >= 1.5) {
    const int k = std::min(31, static_cast<int>(std::lround(effects.blur_px)));
    cv::blur(image, image, cv::Size(k, 1));
  }
  if (effects.lighting.gain != 1.0 || effects.lighting.gamma != 1.0) {
    cv::Mat lut(1, 256, CV_8U);
    for (int i = 0; i < 256; ++i) {
      lut.at<uchar>(i) = cv::saturate_cast<uchar>(255.0 * std::pow(std::min(1.0, effects.lighting.gain * i / 255.0), effects.lighting.gamma));
    }
    cv::LUT(image, lut, image);
  }
  if (effects.noise_sigma > 0.0) {
    // Drawing 900 000 Gaussian numbers per frame would cost more than rendering: frames take a window of
    // a larger noise field drawn once, at an offset that depends on the frame's seed.
    if (noise_field_.empty() || noise_sigma_ != effects.noise_sigma) {
      noise_field_.create(image.rows + kNoiseMargin, image.cols + kNoiseMargin, CV_16SC3);
      cv::RNG rng(0x6e6f697365ULL);
      rng.fill(noise_field_, cv::RNG::NORMAL, 0, effects.noise_sigma);
      noise_sigma_ = effects.noise_sigma;
    }
    const unsigned h = effects.noise_seed * 2654435761u;
    const cv::Rect window(static_cast<int>(h % kNoiseMargin), static_cast<int>((h >> 16) % kNoiseMargin), image.cols, image.rows);
    cv::Mat noisy;
    cv::add(image, noise_field_(window), noisy, cv::noArray(), CV_8U);
    image = noisy;
  }
  return image;
}

}  // namespace ffi::sim
