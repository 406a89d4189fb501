// The verifiers side by side on real seasonal images (shared/datasets/grief_michigan, 5 places x 12
// months; docs/vision.md records the results):
//   - accuracy: the 330 same-place month pairs' flow within 15 px of the ground-truth shift, median error;
//   - inliers on the same-place pairs (what tracking and keyframe selection see);
//   - inliers on different-place pairs (place a month m against place b month m: every "inlier" is
//     false), mean, maximum, and how many pairs reach the tracker's 30 (tracking.min_inliers);
//   - verification time per pair, p50 / p95 / max, over the same-place pairs.
//   - with --orders N, the accuracy again with the query side's keypoints in N - 1 more random orders (a
//     lossless change that moves RANSAC's draws): mean, standard deviation and range over the N orders;
//   verifier_comparison [--features xfeat|orb] [--engine auto|onednn|opencv] [--only NAME-PART] [--orders N] [--json]

#include <CLI/CLI.hpp>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>

#include "ffi/vision/flow_estimator.hpp"
#include "ffi/vision/orb_extractor.hpp"
#include "ffi/vision/vision_config.hpp"
#include "ffi/vision/xfeat_extractor.hpp"
#include "michigan_dataset.hpp"
#include "reordered_features.hpp"
#include "shared_data.hpp"

using namespace ffi::vision;

namespace {

using ffi::test::michigan::kMonths;
using ffi::test::michigan::kPlaces;
using ffi::test::michigan::readAngles;
constexpr int kTrackerMinInliers = 30;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), std::floor(q * static_cast<double>(v.size()))))];
}

struct Variant {
  std::string name;
  VerifierConfig verifier;
};

struct Result {
  int within = 0, pairs = 0;
  double median_error = 0, same_inliers_mean = 0, wrong_inliers_mean = 0, wrong_inliers_max = 0;
  int wrong_pairs = 0, wrong_reaching_tracker = 0;
  double p50_ms = 0, p95_ms = 0, max_ms = 0;
  std::vector<double> within_by_order;  // order 0 first
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Compares the geometric verifiers on the Michigan seasonal images: flow accuracy, true and false inliers, time"};
  std::string features = "xfeat";
  bool json = false;
  app.add_option("--features", features, "feature backend")->check(CLI::IsMember({"xfeat", "orb"}));
  app.add_flag("--json", json, "one JSON object per verifier instead of the table");
  std::string only;
  app.add_option("--only", only, "only the verifiers whose name contains this (e.g. \"bailout\")");
  std::string engine = "auto";
  app.add_option("--engine", engine, "what runs XFeat's network (vision.xfeat.engine)")->check(CLI::IsMember({"auto", "onednn", "opencv"}))->capture_default_str();
  int orders = 1;
  app.add_option("--orders", orders, "orders of the query side's keypoints the accuracy is also scored in")->check(CLI::Range(1, 100))->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    VisionConfig config;
    std::unique_ptr<FeatureExtractor> extractor;
    if (features == "xfeat") {
      if (!ffi::test::haveXFeatModel()) throw std::runtime_error("XFeat model not found at " + ffi::test::xfeatModelPath().string());
      config.xfeat.model_path = ffi::test::xfeatModelPath().string();
      config.xfeat.engine = engine == "onednn" ? XFeatEngine::OneDnn : engine == "opencv" ? XFeatEngine::OpenCv : XFeatEngine::Auto;
      auto xfeat = std::make_unique<XFeatExtractor>(config.xfeat);
      std::fprintf(stderr, "XFeat on %s\n", xfeat->engineName().c_str());
      extractor = std::move(xfeat);
    } else {
      extractor = std::make_unique<OrbExtractor>(config.orb);
    }
    const auto angles = readAngles();
    std::array<std::array<ImageFeatures, kMonths>, kPlaces> f;
    std::fprintf(stderr, "extracting %d images...\n", kPlaces * kMonths);
    for (int p = 0; p < kPlaces; ++p) {
      for (int m = 0; m < kMonths; ++m) {
        f[p][m] = extractor->detectAndCompute(ffi::test::michigan::image(p, m));
      }
    }

    std::vector<Variant> variants;
    const auto add = [&](std::string name, const std::function<void(VerifierConfig&)>& change) {
      if (!only.empty() && name.find(only) == std::string::npos) return;
      VerifierConfig v = config.estimator.verifier;
      change(v);
      variants.push_back({std::move(name), v});
    };
    add("fundamental, ransac (the default until 2026-12-22)", [](VerifierConfig& v) { v.method = RansacMethod::Ransac; });
    add("fundamental, usac", [](VerifierConfig& v) { v.method = RansacMethod::Usac; });
    for (const double sigmas : {0.0, 2.0, 3.0}) {
      add("fundamental, bailout " + std::to_string(static_cast<int>(sigmas)) + " sigmas", [sigmas](VerifierConfig& v) {
        v.method = RansacMethod::Bailout;
        v.bailout_sigmas = sigmas;
      });
    }
    for (const int cap : {1000, 2000}) {
      add("fundamental, bailout 3 sigmas, at most " + std::to_string(cap) + " draws", [cap](VerifierConfig& v) {
        v.method = RansacMethod::Bailout;
        v.max_iterations = cap;
      });
    }
    for (const int cap : {100, 200, 300, 400, 500, 600, 800, 1000}) {
      add("fundamental, ransac, at most " + std::to_string(cap) + " draws", [cap](VerifierConfig& v) {
        v.method = RansacMethod::Ransac;
        v.max_iterations = cap;
      });
    }
    for (const double t : {4.0, 8.0, 16.0, 24.0, 32.0}) {
      add("shift_scale " + std::to_string(static_cast<int>(t)) + " px", [t](VerifierConfig& v) {
        v.model = GeometricModel::ShiftScale;
        v.shift_scale_threshold_px = t;
      });
    }
    add("shift_scale 16 px, scale within [0.85, 1.18]", [](VerifierConfig& v) {
      v.model = GeometricModel::ShiftScale;
      v.shift_scale_threshold_px = 16;
      v.shift_scale_min_scale = 0.85;
    });
    for (const double t : {16.0, 24.0}) {
      for (const RansacMethod m : {RansacMethod::Ransac, RansacMethod::Usac}) {
        add("shift_scale " + std::to_string(static_cast<int>(t)) + " px pre-filter, fundamental " + (m == RansacMethod::Usac ? "usac" : "ransac"),
            [t, m](VerifierConfig& v) {
              v.shift_scale_prefilter = true;
              v.shift_scale_threshold_px = t;
              v.method = m;
            });
      }
    }

    if (!json) {
      std::printf("| verifier | within 15 px | median error | inliers, same place | inliers, different places (mean / max / >= %d) | time p50 / p95 / max "
                  "| within 15 px over %d orders: mean (pairs +- sd, range) |\n|---|---|---|---|---|---|---|\n",
                  kTrackerMinInliers, orders);
    }
    for (const Variant& variant : variants) {
      FlowEstimatorConfig estimator_config = config.estimator;
      estimator_config.verifier = variant.verifier;
      const FlowEstimator estimator(estimator_config);
      Result r;
      std::vector<double> errors, times;
      double same_inliers = 0;
      for (int p = 0; p < kPlaces; ++p) {
        for (int i = 0; i < kMonths; ++i) {
          for (int j = i + 1; j < kMonths; ++j) {
            const PairFlow pf = estimator.estimate(f[p][j], f[p][i]);
            const double truth = -(angles[p][j] - angles[p][i]);
            const double error = pf.flow.valid ? std::abs(pf.value - truth) : 1e9;
            ++r.pairs;
            if (error <= 15.0) ++r.within;
            errors.push_back(error);
            times.push_back(pf.verify_ms);
            same_inliers += static_cast<double>(pf.inliers.size());
          }
        }
      }
      double wrong = 0;
      for (int a = 0; a < kPlaces; ++a) {
        for (int b = 0; b < kPlaces; ++b) {
          if (a == b) continue;
          for (int m = 0; m < kMonths; ++m) {
            const PairFlow pf = estimator.estimate(f[a][m], f[b][m]);
            const double n = static_cast<double>(pf.inliers.size());
            ++r.wrong_pairs;
            wrong += n;
            r.wrong_inliers_max = std::max(r.wrong_inliers_max, n);
            if (n >= kTrackerMinInliers) ++r.wrong_reaching_tracker;
          }
        }
      }
      r.within_by_order.push_back(r.within);
      for (int order = 1; order < orders; ++order) {
        int within = 0;
        for (int p = 0; p < kPlaces; ++p) {
          for (int i = 0; i < kMonths; ++i) {
            for (int j = i + 1; j < kMonths; ++j) {
              const PairFlow pf = estimator.estimate(ffi::test::reordered(f[p][j], static_cast<unsigned>(order)), f[p][i]);
              const double truth = -(angles[p][j] - angles[p][i]);
              if (pf.flow.valid && std::abs(pf.value - truth) <= 15.0) ++within;
            }
          }
        }
        r.within_by_order.push_back(within);
      }
      r.median_error = percentile(errors, 0.5);
      r.same_inliers_mean = same_inliers / r.pairs;
      r.wrong_inliers_mean = wrong / r.wrong_pairs;
      r.p50_ms = percentile(times, 0.5);
      r.p95_ms = percentile(times, 0.95);
      r.max_ms = percentile(times, 1.0);
      double order_mean = 0.0, order_sd = 0.0;
      for (const double w : r.within_by_order) order_mean += w / static_cast<double>(r.within_by_order.size());
      for (const double w : r.within_by_order) order_sd += (w - order_mean) * (w - order_mean);
      if (r.within_by_order.size() > 1) order_sd = std::sqrt(order_sd / static_cast<double>(r.within_by_order.size() - 1));
      const auto [order_min, order_max] = std::minmax_element(r.within_by_order.begin(), r.within_by_order.end());
      if (json) {
        std::printf("{\"verifier\":\"%s\",\"features\":\"%s\",\"pairs\":%d,\"within_15px\":%d,\"median_error_px\":%.2f,\"same_place_inliers_mean\":%.1f,"
                    "\"wrong_pairs\":%d,\"wrong_inliers_mean\":%.1f,\"wrong_inliers_max\":%.0f,\"wrong_reaching_%d\":%d,\"verify_ms_p50\":%.3f,"
                    "\"verify_ms_p95\":%.3f,\"verify_ms_max\":%.3f,\"orders\":%d,\"within_15px_mean\":%.1f,\"within_15px_sd\":%.1f,"
                    "\"within_15px_min\":%.0f,\"within_15px_max\":%.0f}\n",
                    variant.name.c_str(), features.c_str(), r.pairs, r.within, r.median_error, r.same_inliers_mean, r.wrong_pairs,
                    r.wrong_inliers_mean, r.wrong_inliers_max, kTrackerMinInliers, r.wrong_reaching_tracker, r.p50_ms, r.p95_ms, r.max_ms, orders,
                    order_mean, order_sd, *order_min, *order_max);
      } else {
        std::printf("| %s | %.1f %% (%d / %d) | %.1f px | %.0f | %.1f / %.0f / %d of %d | %.2f / %.2f / %.2f ms | %.1f %% (%.1f +- %.1f, %.0f to %.0f) |\n",
                    variant.name.c_str(), 100.0 * r.within / r.pairs, r.within, r.pairs, r.median_error, r.same_inliers_mean, r.wrong_inliers_mean,
                    r.wrong_inliers_max, r.wrong_reaching_tracker, r.wrong_pairs, r.p50_ms, r.p95_ms, r.max_ms, 100.0 * order_mean / r.pairs,
                    order_mean, order_sd, *order_min, *order_max);
      }
      std::fflush(stdout);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "verifier_comparison: %s\n", e.what());
    return 1;
  }
}
