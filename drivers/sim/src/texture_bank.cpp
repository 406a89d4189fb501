#include "ffi/sim/texture_bank.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <random>

#include "ffi/sim/world_loader.hpp"

namespace ffi::sim {

namespace {

cv::Scalar jitter(std::mt19937& rng, cv::Vec3b base, int amount) {
  std::uniform_int_distribution<int> d(-amount, amount);
  const int shade = d(rng);
  return cv::Scalar(std::clamp(base[0] + shade + d(rng) / 3, 0, 255), std::clamp(base[1] + shade + d(rng) / 3, 0, 255),
                    std::clamp(base[2] + shade + d(rng) / 3, 0, 255));
}

cv::Scalar randomColour(std::mt19937& rng) {
  std::uniform_int_distribution<int> c(20, 235);
  return cv::Scalar(c(rng), c(rng), c(rng));
}

void bricks(cv::Mat& t, std::mt19937& rng, cv::Vec3b base) {
  const int rows = 16, bw = t.cols / 8, bh = t.rows / rows;
  t.setTo(cv::Scalar(200, 200, 200) * 0.8);
  for (int r = 0; r < rows; ++r) {
    const int offset = (r % 2) * bw / 2;
    for (int c = -1; c <= 8; ++c) {
      const cv::Rect brick(c * bw + offset + 2, r * bh + 2, bw - 4, bh - 4);
      cv::rectangle(t, brick, jitter(rng, base, 40), cv::FILLED);
    }
  }
}

void posters(cv::Mat& t, std::mt19937& rng, cv::Vec3b base) {
  t.setTo(cv::Scalar(base[0], base[1], base[2]));
  std::uniform_int_distribution<int> x(0, t.cols), y(0, t.rows), w(20, t.cols / 3), h(20, t.rows / 3);
  for (int i = 0; i < 14; ++i) {
    const cv::Rect frame(x(rng), y(rng), w(rng), h(rng));
    cv::rectangle(t, frame, randomColour(rng), cv::FILLED);
    // "Text": short dark bars inside the poster.
    for (int k = 0; k < 6; ++k) {
      const int ly = frame.y + 8 + k * std::max(6, frame.height / 8);
      std::uniform_int_distribution<int> len(frame.width / 4, std::max(frame.width / 4 + 1, frame.width - 10));
      cv::line(t, {frame.x + 6, ly}, {frame.x + 6 + len(rng), ly}, randomColour(rng), 3);
    }
    cv::rectangle(t, frame, cv::Scalar(20, 20, 20), 2);
  }
}

void foliage(cv::Mat& t, std::mt19937& rng, cv::Vec3b base) {
  t.setTo(cv::Scalar(base[0] * 0.5, base[1] * 0.5, base[2] * 0.5));
  std::uniform_int_distribution<int> x(0, t.cols), y(0, t.rows), r(3, 18), a(0, 180);
  for (int i = 0; i < 1600; ++i) {
    cv::ellipse(t, {x(rng), y(rng)}, {r(rng), r(rng) / 2 + 1}, a(rng), 0, 360, jitter(rng, base, 60), cv::FILLED);
  }
}

void tiles(cv::Mat& t, std::mt19937& rng, cv::Vec3b base) {
  const int n = 8, s = t.cols / n;
  t.setTo(cv::Scalar(60, 60, 60));
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) cv::rectangle(t, cv::Rect(c * s + 2, r * s + 2, s - 4, s - 4), jitter(rng, base, 35), cv::FILLED);
  }
  std::uniform_int_distribution<int> x(0, t.cols), y(0, t.rows);
  for (int i = 0; i < 40; ++i) cv::circle(t, {x(rng), y(rng)}, 3, jitter(rng, base, 80), cv::FILLED);  // stains
}

void stones(cv::Mat& t, std::mt19937& rng, cv::Vec3b base) {
  t.setTo(cv::Scalar(base[0] * 0.6, base[1] * 0.6, base[2] * 0.6));
  std::uniform_int_distribution<int> x(0, t.cols), y(0, t.rows), r(6, 26);
  for (int i = 0; i < 500; ++i) {
    const cv::Point c(x(rng), y(rng));
    const int rad = r(rng);
    std::vector<cv::Point> poly;
    for (int k = 0; k < 6; ++k) {
      const double a = k * M_PI / 3 + (rng() % 100) / 200.0;
      poly.emplace_back(c.x + static_cast<int>(rad * std::cos(a)), c.y + static_cast<int>(rad * std::sin(a)));
    }
    cv::fillConvexPoly(t, poly, jitter(rng, base, 45));
  }
}

}  // namespace

cv::Mat generateTexture(const TextureSpec& spec, int size) {
  cv::Mat t(size, size, CV_8UC3);
  std::mt19937 rng(spec.seed * 7919u + 17u);
  if (spec.kind == "bricks") bricks(t, rng, spec.colour);
  else if (spec.kind == "posters") posters(t, rng, spec.colour);
  else if (spec.kind == "foliage") foliage(t, rng, spec.colour);
  else if (spec.kind == "tiles") tiles(t, rng, spec.colour);
  else if (spec.kind == "stones") stones(t, rng, spec.colour);
  else t.setTo(cv::Scalar(spec.colour[0], spec.colour[1], spec.colour[2]));
  // Fine grain everywhere, so that no surface is perfectly flat.
  // Seeded locally: the global RNG would make the texture depend on what ran before.
  cv::Mat grain(t.size(), CV_16SC3), wide;
  cv::RNG grain_rng(spec.seed * 104729u + 3u);
  grain_rng.fill(grain, cv::RNG::NORMAL, 0, spec.kind == "plain" ? 4 : 6);
  t.convertTo(wide, CV_16SC3);
  wide += grain;
  wide.convertTo(t, CV_8UC3);
  cv::GaussianBlur(t, t, cv::Size(3, 3), 0.6);
  return t;
}

TextureBank::TextureBank(const World& world) {
  for (const TextureSpec& spec : world.textures) {
    Texture tex;
    if (spec.kind == "file") {
      tex.image = cv::imread(spec.file, cv::IMREAD_COLOR);
      if (tex.image.empty()) throw WorldError(world.file + ": textures." + spec.name + ".file: cannot read image " + spec.file);
      if (spec.shift_px != 0) {  // roll the columns right, wrapping (the texture repeats)
        const int w = tex.image.cols, s = ((spec.shift_px % w) + w) % w;
        cv::Mat rolled(tex.image.size(), tex.image.type());
        if (s > 0) {
          tex.image.colRange(w - s, w).copyTo(rolled.colRange(0, s));
          tex.image.colRange(0, w - s).copyTo(rolled.colRange(s, w));
          tex.image = rolled;
        }
      }
    } else {
      tex.image = generateTexture(spec);
    }
    tex.pixels_per_m = tex.image.cols / spec.tile_m;
    names_.push_back(spec.name);
    textures_.push_back(std::move(tex));
  }
}

int TextureBank::index(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace ffi::sim
