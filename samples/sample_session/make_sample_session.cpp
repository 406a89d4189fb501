// ffi-sample-session: writes a small raw session from generated images, for trying the toolkit before a
// robot or the simulator is at hand. A camera looks at a procedurally textured panorama (a cylinder of
// radius 5 m around the start), drives 3 m forward while turning left by 25 degrees and back right; the
// images are rendered by mapping each pixel's viewing ray onto the cylinder, so a yaw shifts the image by
// about fx * tan(yaw) and forward motion expands it, as on a real camera. Odometry and ground truth
// are the scripted path.

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <random>

#include "ffi/mapformat/session_store.hpp"

namespace {

constexpr double kRadius = 5.0;  // m, panorama cylinder around the origin

cv::Mat panoramaTexture(unsigned seed) {
  // 4096 px around the cylinder (about 1.3 px per mrad), 768 px tall covering 3 m.
  std::mt19937 rng(seed);
  cv::Mat tex(768, 4096, CV_8UC3, cv::Scalar(110, 120, 130));
  std::uniform_int_distribution<int> x(0, tex.cols - 1), y(0, tex.rows - 1), c(0, 255), r(6, 60);
  for (int i = 0; i < 5000; ++i) {
    const cv::Point p(x(rng), y(rng));
    const cv::Scalar colour(c(rng), c(rng), c(rng));
    if (i % 3 == 0) cv::rectangle(tex, p, p + cv::Point(r(rng), r(rng)), colour, cv::FILLED);
    else if (i % 3 == 1) cv::circle(tex, p, r(rng) / 2, colour, cv::FILLED);
    else cv::line(tex, p, p + cv::Point(r(rng) - 30, r(rng) - 30), colour, 3);
  }
  cv::GaussianBlur(tex, tex, cv::Size(3, 3), 0.8);
  return tex;
}

// Renders the view from (px, py) with heading theta; pinhole fx = fy = f, principal point at the centre.
cv::Mat render(const cv::Mat& tex, double px, double py, double theta, cv::Size size, double f) {
  cv::Mat map_x(size, CV_32F), map_y(size, CV_32F);
  const double cx = size.width / 2.0, cy = size.height / 2.0;
  for (int u = 0; u < size.width; ++u) {
    // Ray direction in the world for column u (x forward, y left; image x grows to the right).
    const double a = theta + std::atan2(-(u - cx), f);
    const double dx = std::cos(a), dy = std::sin(a);
    // Intersection with the cylinder x^2 + y^2 = R^2 from (px, py).
    const double b = px * dx + py * dy, c = px * px + py * py - kRadius * kRadius;
    const double t = -b + std::sqrt(b * b - c);
    const double hx = px + t * dx, hy = py + t * dy;
    const double azimuth = std::atan2(hy, hx);
    const double tex_u = std::fmod((azimuth + M_PI) / (2 * M_PI) * tex.cols + tex.cols, static_cast<double>(tex.cols));
    const double ray_len = t * std::hypot(1.0, (u - cx) / f);  // to keep vertical perspective right
    for (int v = 0; v < size.height; ++v) {
      const double height = -(v - cy) / f * ray_len / std::hypot(1.0, (u - cx) / f);  // m above the camera
      map_x.at<float>(v, u) = static_cast<float>(tex_u);
      map_y.at<float>(v, u) = static_cast<float>(tex.rows / 2.0 - height / 3.0 * tex.rows);
    }
  }
  cv::Mat out;
  cv::remap(tex, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ffi-sample-session: write a small session of generated images (for trying ffi-map)"};
  std::string output = "sample.ffisession";
  int frames = 120;
  unsigned seed = 1;
  bool force = false;
  app.add_option("-o,--output", output, "session file to write")->capture_default_str();
  app.add_option("--frames", frames, "number of frames (10 per second)")->capture_default_str()->check(CLI::Range(2, 100000));
  app.add_option("--seed", seed, "texture seed")->capture_default_str();
  app.add_flag("--force", force, "replace an existing file");
  CLI11_PARSE(app, argc, argv);

  const cv::Size size(640, 480);
  const double f = 500.0;
  ffi::mapformat::SessionInfo info;
  info.robot = "generated";
  info.driver = "ffi-sample-session";
  info.camera = ffi::mapformat::CameraIntrinsics{size.width, size.height, f, f, size.width / 2.0, size.height / 2.0, {}};
  info.config_yaml = "sample_session:\n  frames: " + std::to_string(frames) + "\n  seed: " + std::to_string(seed) + "\n";
  ffi::mapformat::SessionWriterOptions options;
  options.overwrite = force;
  try {
    ffi::mapformat::SessionWriter writer(output, info, options);
    const cv::Mat tex = panoramaTexture(seed);
    writer.addEvent({0, 0, ffi::mapformat::EventLevel::Info, "start", "generated session"});
    for (int i = 0; i < frames; ++i) {
      const double s = static_cast<double>(i) / (frames - 1);  // 0..1 along the path
      const double x = 3.0 * s, y = 0.0;
      const double theta = 25.0 * M_PI / 180.0 * std::sin(M_PI * s) * (s < 0.5 ? 1.0 : 1.0 - 2.0 * (s - 0.5));
      const std::int64_t stamp = static_cast<std::int64_t>(i) * 100'000'000;  // 10 Hz
      std::vector<std::uint8_t> png;
      cv::imencode(".png", render(tex, x, y, theta, size, f), png);
      writer.addFrame({0, stamp, size.width, size.height, "png", std::move(png)});
      writer.addOdometry({0, stamp, x, y, theta, 3.0 / (frames - 1) * 10.0, 0.0});
      writer.addGroundTruth({0, stamp, x, y, theta});
      if (i % 20 == 0) std::fprintf(stderr, "\rframe %d/%d", i + 1, frames);
    }
    writer.addEvent({0, static_cast<std::int64_t>(frames) * 100'000'000, ffi::mapformat::EventLevel::Info, "stop", ""});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nffi-sample-session: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "\rwrote %d frames to %s\n", frames, output.c_str());
  return 0;
}
