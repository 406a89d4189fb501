// What the stored files cost, and what storing them costs in flow accuracy (issue 14, docs/benchmarks.md
// "Files a robot can afford", docs/vision.md "JPEG and int8"):
//   - bytes per frame of each image encoding (PNG, JPEG at several qualities) on simulator frames at
//     640x480 with the camera's noise and blur (office and campus path 1, along their teach paths) and on
//     the Michigan seasonal images (1024x384, also scaled to 640x480's pixel count);
//   - bytes per keyframe of the features (1000 XFeat keypoints: positions, scores, descriptors as f32, f16
//     or int8);
//   - Michigan flow accuracy (330 same-place month pairs within 15 px) when the map side of each pair went
//     through the stored form (image encoded and decoded before extraction, descriptors through the map
//     codec) and the live side is the camera's image as it is: what a map built from a JPEG session sees.
//     Whether a pair lands within 15 px can hinge on which samples RANSAC draws, and it draws them in the
//     matches' order, so each variant is also scored with the live side's keypoints in --orders random
//     orders (a lossless change): mean, standard deviation and range over the orders are the noise floor
//     a difference must clear.
//   storage_comparison [--features xfeat|orb] [--frames N] [--orders N] [--json]

#include <CLI/CLI.hpp>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>

#include "ffi/sim/simulation.hpp"
#include "ffi/sim/world_loader.hpp"
#include "ffi/vision/feature_set_codec.hpp"
#include "ffi/vision/flow_estimator.hpp"
#include "ffi/vision/orb_extractor.hpp"
#include "ffi/vision/vision_config.hpp"
#include "ffi/vision/xfeat_extractor.hpp"
#include "michigan_dataset.hpp"
#include "reordered_features.hpp"
#include "shared_data.hpp"

using namespace ffi::vision;
using ffi::mapformat::DescriptorEncoding;

namespace {

using ffi::test::michigan::kMonths;
using ffi::test::michigan::kPlaces;

struct ImageEncoding {
  std::string name;  // "png" or "jpeg"
  int quality = 0;   // JPEG quality (1..100)
  std::string label() const { return name == "png" ? "png" : "jpeg " + std::to_string(quality); }
};

std::vector<std::uint8_t> encode(const cv::Mat& image, const ImageEncoding& e) {
  std::vector<std::uint8_t> bytes;
  if (e.name == "png") {
    cv::imencode(".png", image, bytes);
  } else {
    cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, e.quality});
  }
  return bytes;
}

cv::Mat throughStorage(const cv::Mat& image, const ImageEncoding& e) {
  if (e.name == "png") return image;  // lossless
  return cv::imdecode(encode(image, e), cv::IMREAD_COLOR);
}

// Poses spread along a world's teach path, facing along it.
std::vector<ffi::sim::Pose> posesAlong(const ffi::sim::World& world, int count) {
  std::vector<ffi::sim::Pose> out;
  const auto& path = world.teach_path;
  if (path.size() < 2) return out;
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  for (int k = 0; k < count; ++k) {
    double s = length * (k + 0.5) / count;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const double dx = path[i].x - path[i - 1].x, dy = path[i].y - path[i - 1].y, l = std::hypot(dx, dy);
      if (s <= l || i + 1 == path.size()) {
        const double f = l > 0 ? std::min(1.0, s / l) : 0.0;
        out.push_back({path[i - 1].x + f * dx, path[i - 1].y + f * dy, std::atan2(dy, dx)});
        break;
      }
      s -= l;
    }
  }
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (const double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double sampleSd(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0;
  for (const double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

using ffi::test::reordered;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"What stored images and descriptors cost in bytes and in Michigan flow accuracy"};
  std::string features = "xfeat";
  int frames = 40;
  int orders = 5;
  bool json = false, descriptors_only = false;
  app.add_option("--features", features, "feature backend")->check(CLI::IsMember({"xfeat", "orb"}))->capture_default_str();
  app.add_option("--frames", frames, "simulator frames per world for the byte counts")->check(CLI::Range(1, 10000))->capture_default_str();
  app.add_option("--orders", orders, "orders of the map side's keypoints each variant is scored in")->check(CLI::Range(1, 100))->capture_default_str();
  app.add_flag("--descriptors-only", descriptors_only, "only the descriptor variants (and PNG float16 for reference)");
  app.add_flag("--json", json, "JSON lines instead of the tables");
  CLI11_PARSE(app, argc, argv);
  try {
    const std::vector<ImageEncoding> encodings{{"png", 0}, {"jpeg", 95}, {"jpeg", 90}, {"jpeg", 85}, {"jpeg", 75}};

    // 1. Bytes per image.
    if (!json) std::printf("## Bytes per image\n\n| images | %s |\n|---|", "png | jpeg 95 | jpeg 90 | jpeg 85 | jpeg 75");
    if (!json) {
      for (std::size_t i = 1; i < encodings.size(); ++i) std::printf("---|");
      std::printf("---|\n");
    }
    const auto report_sizes = [&](const std::string& what, const std::vector<cv::Mat>& images, double scale) {
      if (!json) std::printf("| %s |", what.c_str());
      for (const auto& e : encodings) {
        std::vector<double> sizes;
        for (const auto& image : images) sizes.push_back(static_cast<double>(encode(image, e).size()) * scale);
        if (json) {
          std::printf("{\"images\":\"%s\",\"encoding\":\"%s\",\"count\":%zu,\"mean_kB\":%.1f}\n", what.c_str(), e.label().c_str(), images.size(),
                      mean(sizes) / 1000.0);
        } else {
          std::printf(" %.0f kB |", mean(sizes) / 1000.0);
        }
      }
      if (!json) std::printf("\n");
      std::fflush(stdout);
    };
    for (const std::string name : {"office", "campus_path1"}) {
      auto world = ffi::sim::loadWorld(std::filesystem::path(FFI_SOURCE_DIR) / "samples" / "worlds" / (name + ".yaml"), "static");
      const ffi::sim::Simulation sim(world);
      std::vector<cv::Mat> images;
      for (const auto& pose : posesAlong(world, frames)) images.push_back(sim.renderAt(pose));
      report_sizes("simulator " + name + " " + std::to_string(world.camera.width) + "x" + std::to_string(world.camera.height) + ", " +
                       std::to_string(images.size()) + " frames",
                   images, 1.0);
    }
    std::vector<cv::Mat> michigan;
    for (int p = 0; p < kPlaces; ++p) {
      for (int m = 0; m < kMonths; ++m) michigan.push_back(ffi::test::michigan::image(p, m));
    }
    report_sizes("Michigan 1024x384, 60 images", michigan, 1.0);
    report_sizes("Michigan scaled to 640x480 pixels", michigan, 640.0 * 480.0 / (1024.0 * 384.0));

    // 2. Extractor and estimator.
    VisionConfig config;
    std::unique_ptr<FeatureExtractor> extractor;
    if (features == "xfeat") {
      if (!ffi::test::haveXFeatModel()) throw std::runtime_error("XFeat model not found at " + ffi::test::xfeatModelPath().string());
      config.xfeat.model_path = ffi::test::xfeatModelPath().string();
      extractor = std::make_unique<XFeatExtractor>(config.xfeat);
    } else {
      extractor = std::make_unique<OrbExtractor>(config.orb);
    }
    const FlowEstimator estimator(config.estimator);
    const auto angles = ffi::test::michigan::readAngles();
    std::fprintf(stderr, "extracting %d images as they are...\n", kPlaces * kMonths);
    std::array<std::array<ImageFeatures, kMonths>, kPlaces> live;
    for (int p = 0; p < kPlaces; ++p) {
      for (int m = 0; m < kMonths; ++m) live[p][m] = extractor->detectAndCompute(michigan[static_cast<std::size_t>(p * kMonths + m)]);
    }

    struct Variant {
      ImageEncoding image;
      DescriptorEncoding descriptors;
    };
    std::vector<Variant> variants;
    const DescriptorEncoding float_or_binary_default = DescriptorEncoding::Float16;
    if (!descriptors_only) {
      for (const auto& e : encodings) variants.push_back({e, float_or_binary_default});
    }
    if (features == "xfeat") {
      if (descriptors_only) variants.push_back({{"png", 0}, DescriptorEncoding::Float16});
      variants.push_back({{"png", 0}, DescriptorEncoding::Float32});
      variants.push_back({{"png", 0}, DescriptorEncoding::Int8});
      for (const int q : {95, 90, 85}) variants.push_back({{"jpeg", q}, DescriptorEncoding::Int8});
    }
    if (!json) {
      std::printf("\n## Michigan flow accuracy, map side stored (%s)\n\n| map image | descriptors | features per keyframe | within 15 px, as extracted | "
                  "median error | within 15 px over %d orders of the live keypoints: mean +- sd (range) |\n|---|---|---|---|---|---|\n",
                  features.c_str(), orders);
    }
    for (const auto& variant : variants) {
      std::fprintf(stderr, "map side through %s, %s...\n", variant.image.label().c_str(), std::string(ffi::mapformat::toString(variant.descriptors)).c_str());
      std::array<std::array<ImageFeatures, kMonths>, kPlaces> stored;
      std::vector<double> feature_bytes;
      for (int p = 0; p < kPlaces; ++p) {
        for (int m = 0; m < kMonths; ++m) {
          const cv::Mat& image = michigan[static_cast<std::size_t>(p * kMonths + m)];
          const ImageFeatures extracted = extractor->detectAndCompute(throughStorage(image, variant.image));
          const auto set = toFeatureSet(extracted, variant.descriptors);
          feature_bytes.push_back(static_cast<double>(set.keypoints.size() * (sizeof(ffi::mapformat::Keypoint) + sizeof(float)) + set.descriptors.size()));
          stored[p][m] = fromFeatureSet(set, image.size());
        }
      }
      int within = 0, pairs = 0;
      std::vector<double> errors, within_by_order;
      for (int order = 0; order < orders; ++order) {
        int count = 0;
        for (int p = 0; p < kPlaces; ++p) {
          for (int j = 1; j < kMonths; ++j) {
            const ImageFeatures live_side = reordered(live[p][j], static_cast<unsigned>(order));
            for (int i = 0; i < j; ++i) {
              const PairFlow pf = estimator.estimate(live_side, stored[p][i]);
              const double truth = -(angles[p][j] - angles[p][i]);
              const double error = pf.flow.valid ? std::abs(pf.value - truth) : 1e9;
              if (error <= 15.0) ++count;
              if (order == 0) {
                ++pairs;
                errors.push_back(error);
              }
            }
          }
        }
        if (order == 0) within = count;
        within_by_order.push_back(count);
      }
      std::sort(errors.begin(), errors.end());
      const double median = errors[errors.size() / 2];
      const auto [lowest, highest] = std::minmax_element(within_by_order.begin(), within_by_order.end());
      const std::string descriptors(ffi::mapformat::toString(variant.descriptors));
      if (json) {
        std::printf("{\"features\":\"%s\",\"map_image\":\"%s\",\"descriptors\":\"%s\",\"feature_kB\":%.1f,\"pairs\":%d,\"within_15px\":%d,"
                    "\"median_error_px\":%.2f,\"orders\":%d,\"within_15px_mean\":%.1f,\"within_15px_sd\":%.1f,\"within_15px_min\":%.0f,"
                    "\"within_15px_max\":%.0f}\n",
                    features.c_str(), variant.image.label().c_str(), descriptors.c_str(), mean(feature_bytes) / 1000.0, pairs, within, median, orders,
                    mean(within_by_order), sampleSd(within_by_order), *lowest, *highest);
      } else {
        std::printf("| %s | %s | %.0f kB | %.1f %% (%d / %d) | %.1f px | %.1f +- %.1f (%.0f to %.0f) = %.1f %% |\n", variant.image.label().c_str(),
                    descriptors.c_str(), mean(feature_bytes) / 1000.0, 100.0 * within / pairs, within, pairs, median, mean(within_by_order),
                    sampleSd(within_by_order), *lowest, *highest, 100.0 * mean(within_by_order) / pairs);
      }
      std::fflush(stdout);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "storage_comparison: %s\n", e.what());
    return 1;
  }
}
