// Per-stage timings of the vision pipeline at 640x480 (docs/benchmarks.md records the results).
//   vision_benchmark [--benchmark_filter=...]   XFeat stages need the model ($FFI_SHARED_DIR or the
//   shared folder configured in CMake); they are skipped without it.

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include <memory>
#include <string>

#include "ffi/vision/feature_flow.hpp"
#include "ffi/vision/feature_matcher.hpp"
#include "ffi/vision/geometric_verifier.hpp"
#include "ffi/vision/orb_extractor.hpp"
#include "ffi/vision/xfeat_extractor.hpp"
#include "shared_data.hpp"
#include "synthetic_images.hpp"

using namespace ffi::vision;

namespace {

const cv::Mat& sceneImage() {
  static const cv::Mat image = ffi::test::window(ffi::test::texturedScene({900, 520}, 42), 100);
  return image;
}

const cv::Mat& shiftedImage() {
  static const cv::Mat image = ffi::test::window(ffi::test::texturedScene({900, 520}, 42), 120);
  return image;
}

std::unique_ptr<XFeatExtractor> makeXFeat(bool unfold_as_convolution, XFeatEngine engine) {
  if (!ffi::test::haveXFeatModel()) return {};
  XFeatConfig config;
  config.model_path = ffi::test::xfeatModelPath().string();
  config.threads = 2;
  config.unfold_as_convolution = unfold_as_convolution;
  config.engine = engine;
  return std::make_unique<XFeatExtractor>(config);
}

XFeatExtractor* checked(benchmark::State& state, const std::unique_ptr<XFeatExtractor>& extractor) {
  if (!extractor) {
    state.SkipWithError("XFeat model not found");
    return nullptr;
  }
  state.SetLabel(extractor->engineName() + (extractor->unfoldAsConvolution() ? "" : ", unfold as exported"));
  return extractor.get();
}

// The default extractor: oneDNN where this build has it (onednn_network.hpp), the unfold block as one
// convolution (xfeat_graph_rewrite.hpp).
XFeatExtractor* xfeat(benchmark::State& state) {
  static std::unique_ptr<XFeatExtractor> extractor = makeXFeat(true, XFeatEngine::Auto);
  return checked(state, extractor);
}

// OpenCV's DNN with the unfold block as one convolution (`vision.xfeat.engine: opencv`).
XFeatExtractor* xfeatOpenCv(benchmark::State& state) {
  static std::unique_ptr<XFeatExtractor> extractor = makeXFeat(true, XFeatEngine::OpenCv);
  return checked(state, extractor);
}

// OpenCV's DNN on the network exactly as exported (`engine: opencv`, `unfold_as_convolution: false`).
XFeatExtractor* xfeatAsExported(benchmark::State& state) {
  static std::unique_ptr<XFeatExtractor> extractor = makeXFeat(false, XFeatEngine::OpenCv);
  return checked(state, extractor);
}

cv::Mat greyInput() {
  cv::Mat grey;
  cv::cvtColor(sceneImage(), grey, cv::COLOR_BGR2GRAY);
  return grey;
}

void XFeatForward(benchmark::State& state) {
  auto* x = xfeat(state);
  if (!x) return;
  const cv::Mat grey = greyInput();
  for (auto _ : state) benchmark::DoNotOptimize(x->forward(grey));
}

void XFeatForwardOpenCv(benchmark::State& state) {
  auto* x = xfeatOpenCv(state);
  if (!x) return;
  const cv::Mat grey = greyInput();
  for (auto _ : state) benchmark::DoNotOptimize(x->forward(grey));
}

void XFeatForwardAsExported(benchmark::State& state) {
  auto* x = xfeatAsExported(state);
  if (!x) return;
  const cv::Mat grey = greyInput();
  for (auto _ : state) benchmark::DoNotOptimize(x->forward(grey));
}

void XFeatPostProcessing(benchmark::State& state) {
  auto* x = xfeat(state);
  if (!x) return;
  const auto outputs = x->forward(greyInput());
  for (auto _ : state) benchmark::DoNotOptimize(x->decode(outputs, {}));
}

void XFeatExtractWhole(benchmark::State& state) {
  auto* x = xfeat(state);
  if (!x) return;
  for (auto _ : state) benchmark::DoNotOptimize(x->detectAndCompute(sceneImage()));
}

void XFeatExtractWholeOpenCv(benchmark::State& state) {
  auto* x = xfeatOpenCv(state);
  if (!x) return;
  for (auto _ : state) benchmark::DoNotOptimize(x->detectAndCompute(sceneImage()));
}

void OrbExtraction(benchmark::State& state) {
  OrbExtractor orb;
  for (auto _ : state) benchmark::DoNotOptimize(orb.detectAndCompute(sceneImage()));
}

ImageFeatures randomUnitDescriptors(int n, unsigned seed) {
  ImageFeatures f;
  f.descriptors.create(n, 64, CV_32F);
  cv::RNG rng(seed);
  rng.fill(f.descriptors, cv::RNG::NORMAL, 0, 1);
  for (int i = 0; i < n; ++i) cv::normalize(f.descriptors.row(i), f.descriptors.row(i));
  f.keypoints.assign(static_cast<std::size_t>(n), cv::Point2f(0, 0));
  f.scores.assign(static_cast<std::size_t>(n), 1.f);
  return f;
}

void Matching1000x1000(benchmark::State& state) {
  const ImageFeatures a = randomUnitDescriptors(1000, 1), b = randomUnitDescriptors(1000, 2);
  const FeatureMatcher matcher;
  for (auto _ : state) benchmark::DoNotOptimize(matcher.match(a, b));
}

void MatchingOrb1000x1000(benchmark::State& state) {
  ImageFeatures a, b;
  a.kind = b.kind = DescriptorKind::Binary;
  a.descriptors.create(1000, 32, CV_8U);
  b.descriptors.create(1000, 32, CV_8U);
  cv::randu(a.descriptors, 0, 256);
  cv::randu(b.descriptors, 0, 256);
  a.keypoints.resize(1000);
  b.keypoints.resize(1000);
  const FeatureMatcher matcher;
  for (auto _ : state) benchmark::DoNotOptimize(matcher.match(a, b));
}

// Real matches between two views, for the RANSAC and flow stages.
struct RealMatches {
  ImageFeatures q, r;
  std::vector<FeatureMatch> matches;
  std::vector<int> inliers;
};

const RealMatches& realMatches() {
  static const RealMatches m = [] {
    RealMatches out;
    OrbExtractor orb;
    out.q = orb.detectAndCompute(shiftedImage());
    out.r = orb.detectAndCompute(sceneImage());
    out.matches = FeatureMatcher().match(out.q, out.r);
    out.inliers = verifyMatches(out.q.keypoints, out.r.keypoints, out.matches, VerifierConfig{});
    return out;
  }();
  return m;
}

// The verifiers measured: OpenCV's classic RANSAC (the default until 2026-12-22), OpenCV's USAC, the
// bail-out RANSAC (the default since; with and without its test), the shift-scale consensus alone, and the
// shift-scale pre-filter before USAC.
VerifierConfig verifier(const std::string& name) {
  VerifierConfig config;
  if (name.rfind("ransac", 0) == 0) config.method = RansacMethod::Ransac;
  if (name == "usac") config.method = RansacMethod::Usac;
  if (name == "ransac_2000") config.max_iterations = 2000;  // the default before 2026-12-17
  if (name == "ransac_500") config.max_iterations = 500;
  if (name == "bailout") config.method = RansacMethod::Bailout;
  if (name == "bailout_0_sigmas") {  // the same seven-point RANSAC, every hypothesis scored (the exact cut only)
    config.method = RansacMethod::Bailout;
    config.bailout_sigmas = 0.0;
  }
  if (name == "shift_scale_24px") {
    config.model = GeometricModel::ShiftScale;
    config.shift_scale_threshold_px = 24;
  }
  if (name == "prefilter_24px_usac") {
    config.shift_scale_prefilter = true;
    config.shift_scale_threshold_px = 24;
    config.method = RansacMethod::Usac;
  }
  return config;
}

void RansacFundamental(benchmark::State& state, const std::string& name) {
  const auto& m = realMatches();
  const VerifierConfig config = verifier(name);
  for (auto _ : state) benchmark::DoNotOptimize(verifyMatches(m.q.keypoints, m.r.keypoints, m.matches, config));
  state.counters["matches"] = static_cast<double>(m.matches.size());
}

// The same matches with 60 % of them replaced by random pairs: the inlier ratio of seasonal change.
void RansacFundamental40PercentInliers(benchmark::State& state, const std::string& name) {
  const auto& m = realMatches();
  std::vector<FeatureMatch> noisy = m.matches;
  cv::RNG rng(7);
  for (std::size_t i = 0; i < noisy.size(); ++i) {
    if (i % 5 >= 2) noisy[i].reference = rng.uniform(0, static_cast<int>(m.r.size()));
  }
  const VerifierConfig config = verifier(name);
  std::size_t inliers = 0;
  for (auto _ : state) inliers = verifyMatches(m.q.keypoints, m.r.keypoints, noisy, config).size();
  state.counters["matches"] = static_cast<double>(noisy.size());
  state.counters["inliers"] = static_cast<double>(inliers);
}

void RansacHomography(benchmark::State& state) {
  const auto& m = realMatches();
  VerifierConfig config;
  config.model = GeometricModel::Homography;
  for (auto _ : state) benchmark::DoNotOptimize(verifyMatches(m.q.keypoints, m.r.keypoints, m.matches, config));
}

void FlowStatistics(benchmark::State& state) {
  const auto& m = realMatches();
  for (auto _ : state) {
    benchmark::DoNotOptimize(computeFeatureFlow(m.q.keypoints, m.r.keypoints, m.matches, m.inliers, FlowConfig{}));
  }
  state.counters["inliers"] = static_cast<double>(m.inliers.size());
}

}  // namespace

BENCHMARK(XFeatForward)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(XFeatForwardOpenCv)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(XFeatForwardAsExported)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(XFeatPostProcessing)->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime();
BENCHMARK(XFeatExtractWhole)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(XFeatExtractWholeOpenCv)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(OrbExtraction)->Unit(benchmark::kMillisecond);
BENCHMARK(Matching1000x1000)->Unit(benchmark::kMillisecond);
BENCHMARK(MatchingOrb1000x1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental, ransac, std::string("ransac"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental, usac, std::string("usac"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental, bailout, std::string("bailout"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental, shift_scale_24px, std::string("shift_scale_24px"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental, prefilter_24px_usac, std::string("prefilter_24px_usac"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental40PercentInliers, ransac, std::string("ransac"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental40PercentInliers, ransac_2000, std::string("ransac_2000"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental40PercentInliers, ransac_500, std::string("ransac_500"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental40PercentInliers, usac, std::string("usac"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental40PercentInliers, bailout, std::string("bailout"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental40PercentInliers, bailout_0_sigmas, std::string("bailout_0_sigmas"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental40PercentInliers, shift_scale_24px, std::string("shift_scale_24px"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RansacFundamental40PercentInliers, prefilter_24px_usac, std::string("prefilter_24px_usac"))->Unit(benchmark::kMillisecond);
BENCHMARK(RansacHomography)->Unit(benchmark::kMillisecond);
BENCHMARK(FlowStatistics)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
