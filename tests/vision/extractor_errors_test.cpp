// A missing, foreign or wrong model is a clear error naming the path and the fix.

#include <gtest/gtest.h>

#include <opencv2/dnn.hpp>

#include <fstream>

#include "ffi/vision/sha256.hpp"
#include "ffi/vision/vision_config.hpp"
#include "ffi/vision/vision_error.hpp"
#include "ffi/vision/xfeat_extractor.hpp"
#include "shared_data.hpp"
#include "temp_dir.hpp"
#include "tiny_onnx.hpp"

using namespace ffi::vision;

namespace {

void expectModelError(const std::string& path, const std::string& words) {
  XFeatConfig config;
  config.model_path = path;
  try {
    XFeatExtractor extractor(config);
    ADD_FAILURE() << "no error for " << path;
  } catch (const VisionError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(words), std::string::npos) << message;
    EXPECT_NE(message.find("FFI_XFEAT_MODEL"), std::string::npos) << "no fix offered: " << message;
  }
}

}  // namespace

TEST(XFeatModelErrors, MissingFile) {
  ffi::test::TempDir dir;
  expectModelError((dir / "nope.onnx").string(), "not found");
}

TEST(XFeatModelErrors, FileThatIsNotOnnx) {
  ffi::test::TempDir dir;
  const auto path = dir / "model.onnx";
  std::ofstream(path) << "this is not a network\n";
  expectModelError(path.string(), "not a loadable ONNX");
}

TEST(XFeatModelErrors, OnnxNetworkThatIsNotXFeat) {
  ffi::test::TempDir dir;
  const auto path = dir / "identity.onnx";
  ffi::test::writeIdentityOnnx(path.string(), {1, 1, 240, 320});
  ASSERT_NO_THROW(cv::dnn::readNetFromONNX(path.string())) << "the hand-written model itself must load";
  expectModelError(path.string(), "[1, 1, 480, 640]");
}

TEST(XFeatModelErrors, AutoBackendFallsBackToOrbWithoutAModel) {
  VisionConfig config;
  config.xfeat.model_path = "/nonexistent/xfeat.onnx";
  EXPECT_EQ(resolvedBackend(config), Backend::Orb);
  EXPECT_EQ(makeExtractor(config)->identity().name, "orb");
  config.backend = Backend::XFeat;
  EXPECT_THROW(makeExtractor(config), VisionError);
}

TEST(XFeatModel, IdentityRecordsTheModelHash) {
  if (!ffi::test::haveXFeatModel()) GTEST_SKIP() << "XFeat model not found";
  XFeatConfig config;
  config.model_path = ffi::test::xfeatModelPath().string();
  XFeatExtractor extractor(config);
  // The digest ../shared/models/README.md gives for the file.
  EXPECT_EQ(extractor.identity().model_sha256, "004805831a50b73bd6c2605913508d65b938a690160e1ff7f3a2f7ede8e4428c");
  EXPECT_EQ(extractor.identity().keypoint_budget, 1000);
}

TEST(Sha256, KnownDigests) {
  EXPECT_EQ(sha256Hex("", 0), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc", 3), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const std::string million(1'000'000, 'a');
  EXPECT_EQ(sha256Hex(million.data(), million.size()), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}
