// Feature flow on real seasonal images (../shared/datasets/grief_michigan): 5 places x 12 months,
// all 66 month pairs per place, against the hand-made ground-truth shifts.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include "ffi/vision/flow_estimator.hpp"
#include "ffi/vision/orb_extractor.hpp"
#include "ffi/vision/vision_config.hpp"
#include "ffi/vision/xfeat_extractor.hpp"
#include "shared_data.hpp"

using namespace ffi::vision;

namespace {

constexpr int kPlaces = 5, kMonths = 12;

std::filesystem::path datasetDir() { return ffi::test::sharedDir() / "datasets" / "grief_michigan"; }

// angles[place][month]: x_in_month_j = x_in_month_1 + angles[place][j] (dataset README).
std::array<std::array<double, kMonths>, kPlaces> readAngles() {
  std::array<std::array<double, kMonths>, kPlaces> angles{};
  std::ifstream in(datasetDir() / "ground_truth" / "angles.txt");
  std::string line;
  for (int p = 0; p < kPlaces && std::getline(in, line); ++p) {
    std::istringstream row(line);
    for (int m = 0; m < kMonths; ++m) row >> angles[p][m];  // a 13th value on row 2 is ignored
  }
  return angles;
}

struct Accuracy {
  int pairs = 0, within = 0, no_result = 0;
  double median_error = 0.0;
  double share() const { return pairs ? static_cast<double>(within) / pairs : 0.0; }
};

Accuracy evaluate(FeatureExtractor& extractor, const FlowEstimator& estimator) {
  const auto angles = readAngles();
  std::array<std::array<ImageFeatures, kMonths>, kPlaces> features;
  for (int p = 0; p < kPlaces; ++p) {
    for (int m = 0; m < kMonths; ++m) {
      char name[16];
      std::snprintf(name, sizeof name, "%02d%02d.png", m + 1, p + 1);
      const cv::Mat image = cv::imread((datasetDir() / "images" / name).string(), cv::IMREAD_COLOR);
      EXPECT_FALSE(image.empty()) << name;
      features[p][m] = extractor.detectAndCompute(image);
    }
  }
  Accuracy acc;
  std::vector<double> errors;
  for (int p = 0; p < kPlaces; ++p) {
    for (int i = 0; i < kMonths; ++i) {
      for (int j = i + 1; j < kMonths; ++j) {
        const PairFlow result = estimator.estimate(features[p][j], features[p][i]);  // f(month j | month i)
        const double truth = -(angles[p][j] - angles[p][i]);
        ++acc.pairs;
        const double error = result.flow.valid ? std::abs(result.value - truth) : 1e9;
        if (!result.flow.valid) ++acc.no_result;
        if (error <= 15.0) ++acc.within;
        errors.push_back(error);
      }
    }
  }
  std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(errors.size() / 2), errors.end());
  acc.median_error = errors[errors.size() / 2];
  return acc;
}

void report(const char* name, const Accuracy& a) {
  std::printf("[ info ] %s: %d of %d pairs within 15 px (%.1f %%), median error %.1f px, %d without a result\n", name,
              a.within, a.pairs, 100.0 * a.share(), a.median_error, a.no_result);
}

}  // namespace

TEST(MichiganFlow, XFeatLandsAtLeast85PercentWithin15Px) {
  if (!std::filesystem::is_directory(datasetDir())) GTEST_SKIP() << "dataset not found at " << datasetDir();
  if (!ffi::test::haveXFeatModel()) GTEST_SKIP() << "XFeat model not found at " << ffi::test::xfeatModelPath();
  VisionConfig config;  // the defaults are what is tested
  config.xfeat.model_path = ffi::test::xfeatModelPath().string();
  XFeatExtractor xfeat(config.xfeat);
  const Accuracy acc = evaluate(xfeat, FlowEstimator(config.estimator));
  report("XFeat", acc);
  EXPECT_EQ(acc.pairs, 330);
  EXPECT_GE(acc.share(), 0.85);
}

TEST(MichiganFlow, OrbFigureForComparison) {
  if (!std::filesystem::is_directory(datasetDir())) GTEST_SKIP() << "dataset not found at " << datasetDir();
  VisionConfig config;
  OrbExtractor orb(config.orb);
  const Accuracy acc = evaluate(orb, FlowEstimator(config.estimator));
  report("ORB", acc);
  EXPECT_EQ(acc.pairs, 330);
  // ORB is the fallback, not the method: it must still beat a coin toss by a wide margin.
  EXPECT_GE(acc.share(), 0.30);
}
