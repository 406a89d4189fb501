// The oneDNN runner: every operator it implements gives OpenCV DNN's numbers on a small graph built here
// (the same bytes through both), XFeat gives OpenCV's outputs and keypoints on a real image, and what
// it does not implement is refused by node name before anything runs.

#include <gtest/gtest.h>

#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ffi/vision/onednn_network.hpp"
#include "ffi/vision/onnx_graph.hpp"
#include "ffi/vision/vision_error.hpp"
#include "ffi/vision/xfeat_extractor.hpp"
#include "shared_data.hpp"

using namespace ffi::vision;

namespace {

OnnxAttribute ints(const std::string& name, std::vector<std::int64_t> v) {
  OnnxAttribute a;
  a.name = name;
  a.type = OnnxAttribute::kInts;
  a.ints = std::move(v);
  return a;
}
OnnxAttribute text(const std::string& name, const std::string& v) {
  OnnxAttribute a;
  a.name = name;
  a.type = OnnxAttribute::kString;
  a.s = v;
  return a;
}
OnnxAttribute real(const std::string& name, float v) {
  OnnxAttribute a;
  a.name = name;
  a.type = OnnxAttribute::kFloat;
  a.f = v;
  return a;
}
OnnxNode node(const std::string& op, const std::string& name, std::vector<std::string> in, std::vector<std::string> out,
              const std::vector<OnnxAttribute>& attributes = {}) {
  OnnxNode n = makeOnnxNode(op, name, std::move(in), std::move(out));
  for (const OnnxAttribute& a : attributes) appendOnnxAttribute(n, a);
  return n;
}
OnnxTensor floats(const std::string& name, std::vector<std::int64_t> dims, unsigned seed) {
  OnnxTensor t;
  t.name = name;
  t.dims = std::move(dims);
  t.data_type = OnnxTensor::kFloat;
  std::size_t n = 1;
  for (const auto d : t.dims) n *= static_cast<std::size_t>(d);
  cv::RNG rng(seed);
  for (std::size_t i = 0; i < n; ++i) t.floats.push_back(static_cast<float>(rng.uniform(-0.5, 0.5)));
  return t;
}
OnnxTensor int64s(const std::string& name, std::vector<std::int64_t> values) {
  OnnxTensor t;
  t.name = name;
  t.dims = {static_cast<std::int64_t>(values.size())};
  t.data_type = OnnxTensor::kInt64;
  t.ints = std::move(values);
  return t;
}

// x [1, 1, 16, 20] -> InstanceNormalization -> Conv 3x3 (1 -> 4, pads 1) + Relu -> AveragePool 2x2 ->
// Conv 3x3 stride 2 (4 -> 8) -> Resize (linear, pytorch_half_pixel, its size computed by Shape, Slice
// and Concat as XFeat's export does) + Conv 1x1 (4 -> 8, no bias) -> Add -> Sigmoid.
std::string smallNetwork() {
  std::vector<OnnxNode> nodes{
      node("InstanceNormalization", "norm", {"x", "norm_scale", "norm_bias"}, {"n"}, {real("epsilon", 1e-5f)}),
      node("Conv", "conv1", {"n", "w1", "b1"}, {"c1"}, {ints("kernel_shape", {3, 3}), ints("pads", {1, 1, 1, 1}), ints("strides", {1, 1})}),
      node("Relu", "relu1", {"c1"}, {"r1"}),
      node("AveragePool", "pool", {"r1"}, {"p"}, {ints("kernel_shape", {2, 2}), ints("strides", {2, 2})}),
      node("Conv", "conv2", {"p", "w2", "b2"}, {"c2"}, {ints("kernel_shape", {3, 3}), ints("pads", {1, 1, 1, 1}), ints("strides", {2, 2})}),
      node("Shape", "shape", {"c2"}, {"s"}),
      node("Slice", "slice", {"s", "start", "end", "axis"}, {"nc"}),
      node("Concat", "concat", {"nc", "hw"}, {"sizes"}, {}),
      node("Resize", "resize", {"c2", "roi", "scales", "sizes"}, {"up"},
           {text("mode", "linear"), text("coordinate_transformation_mode", "pytorch_half_pixel")}),
      node("Conv", "conv3", {"p", "w3"}, {"c3"}, {ints("kernel_shape", {1, 1})}),
      node("Add", "add", {"up", "c3"}, {"sum"}),
      node("Sigmoid", "sigmoid", {"sum"}, {"out"}),
  };
  appendOnnxAttribute(nodes[7], [] {
    OnnxAttribute a;
    a.name = "axis";
    a.type = OnnxAttribute::kInt;
    a.i = 0;
    return a;
  }());
  OnnxTensor empty;
  empty.name = "roi";
  empty.data_type = OnnxTensor::kFloat;
  empty.dims = {0};
  OnnxTensor no_scales = empty;
  no_scales.name = "scales";
  OnnxTensor norm_scale = floats("norm_scale", {1}, 1), norm_bias = floats("norm_bias", {1}, 2);
  norm_scale.floats = {1.5f};
  std::vector<std::string> init{encodeInitializer(norm_scale), encodeInitializer(norm_bias),
                                encodeInitializer(floats("w1", {4, 1, 3, 3}, 3)), encodeInitializer(floats("b1", {4}, 4)),
                                encodeInitializer(floats("w2", {8, 4, 3, 3}, 5)), encodeInitializer(floats("b2", {8}, 6)),
                                encodeInitializer(floats("w3", {8, 4, 1, 1}, 7)), encodeInitializer(int64s("start", {0})),
                                encodeInitializer(int64s("end", {2})), encodeInitializer(int64s("axis", {0})),
                                encodeInitializer(int64s("hw", {8, 10})), encodeInitializer(empty), encodeInitializer(no_scales)};
  return encodeOnnxModel(nodes, init, "x", {1, 1, 16, 20}, {"out", "c2"});
}

cv::Mat randomBlob(const std::vector<int>& shape, unsigned seed) {
  cv::Mat blob(static_cast<int>(shape.size()), shape.data(), CV_32F);
  cv::RNG(seed).fill(blob, cv::RNG::UNIFORM, 0.f, 1.f);
  return blob;
}

double relativeDifference(const cv::Mat& a, const cv::Mat& b) {
  return cv::norm(a.reshape(1, 1), b.reshape(1, 1), cv::NORM_INF) / (1.0 + cv::norm(a.reshape(1, 1), cv::NORM_INF));
}

std::string refusal(const std::string& onnx, const std::vector<int>& shape) {
  try {
    OneDnnNetwork net(onnx, "x", shape, 1);
  } catch (const VisionError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(OneDnnNetwork, EveryOperatorGivesOpenCvsNumbersOnASmallGraph) {
  if (!OneDnnNetwork::available()) GTEST_SKIP() << "built without oneDNN (libdnnl-dev)";
  const std::string onnx = smallNetwork();
  cv::dnn::Net reference = cv::dnn::readNetFromONNX(onnx.data(), onnx.size());
  OneDnnNetwork net(onnx, "x", {1, 1, 16, 20}, 2);
  for (const unsigned seed : {1u, 2u}) {
    const cv::Mat x = randomBlob({1, 1, 16, 20}, seed);
    reference.setInput(x, "x");
    std::vector<cv::Mat> expected;
    reference.forward(expected, std::vector<cv::String>{"out", "c2"});
    const std::vector<cv::Mat> got = net.forward(x, {"out", "c2"});
    ASSERT_EQ(got.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      ASSERT_EQ(got[k].size, expected[k].size) << "output " << k;
      EXPECT_LT(relativeDifference(expected[k], got[k]), 1e-5) << "output " << k << ", seed " << seed;
    }
    EXPECT_GT(cv::norm(got[1].reshape(1, 1), cv::NORM_INF), 0.01);  // not a blank output agreeing by accident
  }
  EXPECT_NE(net.summary().find("3 Conv (1 with Relu)"), std::string::npos) << net.summary();
}

TEST(OneDnnNetwork, RefusesWhatItDoesNotImplementByNodeName) {
  if (!OneDnnNetwork::available()) GTEST_SKIP() << "built without oneDNN (libdnnl-dev)";
  // An operator it does not run.
  std::string why = refusal(encodeOnnxModel({node("LeakyRelu", "leaky", {"x"}, {"y"})}, {}, "x", {1, 1, 8, 8}, {"y"}), {1, 1, 8, 8});
  EXPECT_NE(why.find("'leaky' (LeakyRelu)"), std::string::npos) << why;
  // Weights for 3 input channels on a 1-channel input.
  why = refusal(encodeOnnxModel({node("Conv", "conv", {"x", "w"}, {"y"}, {ints("kernel_shape", {3, 3})})},
                                {encodeInitializer(floats("w", {4, 3, 3, 3}, 1))}, "x", {1, 1, 8, 8}, {"y"}),
                {1, 1, 8, 8});
  EXPECT_NE(why.find("'conv' (Conv)"), std::string::npos) << why;
  EXPECT_NE(why.find("3 input channels"), std::string::npos) << why;
  // Grouped convolution, nearest resizing, a graph output nothing computes.
  why = refusal(encodeOnnxModel({node("Conv", "grouped", {"x", "w"}, {"y"}, {ints("kernel_shape", {1, 1})})},
                                {encodeInitializer(floats("w", {2, 1, 1, 1}, 1))}, "x", {1, 2, 8, 8}, {"y"}),
                {1, 2, 8, 8});
  EXPECT_NE(why.find("'grouped'"), std::string::npos) << why;
  why = refusal(encodeOnnxModel({node("Resize", "nearest", {"x", "", "scales"}, {"y"})}, {encodeInitializer([] {
                                  OnnxTensor t;
                                  t.name = "scales";
                                  t.dims = {4};
                                  t.data_type = OnnxTensor::kFloat;
                                  t.floats = {1, 1, 2, 2};
                                  return t;
                                }())},
                                "x", {1, 1, 8, 8}, {"y"}),
                {1, 1, 8, 8});
  EXPECT_NE(why.find("mode 'nearest'"), std::string::npos) << why;
  why = refusal(encodeOnnxModel({node("Relu", "relu", {"x"}, {"y"})}, {}, "x", {1, 1, 8, 8}, {"y", "z"}), {1, 1, 8, 8});
  EXPECT_NE(why.find("'z' is not computed"), std::string::npos) << why;
  // Not ONNX at all, and a shape that is not 1 x C x H x W.
  EXPECT_NE(refusal("not a network", {1, 1, 8, 8}).find("not an ONNX model"), std::string::npos);
  EXPECT_NE(refusal(encodeOnnxModel({node("Relu", "relu", {"x"}, {"y"})}, {}, "x", {1, 1, 8, 8}, {"y"}), {2, 1, 8, 8}).find("1 x C x H x W"),
            std::string::npos);
}

TEST(OneDnnNetwork, RefusesAnInputOfAnotherShapeAndUnknownOutputs) {
  if (!OneDnnNetwork::available()) GTEST_SKIP() << "built without oneDNN (libdnnl-dev)";
  OneDnnNetwork net(encodeOnnxModel({node("Relu", "relu", {"x"}, {"y"})}, {}, "x", {1, 1, 8, 8}, {"y"}), "x", {1, 1, 8, 8}, 1);
  EXPECT_THROW(net.forward(randomBlob({1, 1, 8, 9}, 1), {"y"}), VisionError);
  EXPECT_THROW(net.forward(randomBlob({1, 1, 8, 8}, 1), {"nothing"}), VisionError);
  const cv::Mat x = randomBlob({1, 1, 8, 8}, 1) - 0.5;
  const cv::Mat y = net.forward(x, {"y"}).front();
  const cv::Mat by_hand = cv::max(x, 0.0);
  EXPECT_EQ(cv::norm(y.reshape(1, 1), by_hand.reshape(1, 1), cv::NORM_INF), 0.0);  // Relu by hand
  EXPECT_GT(cv::norm(by_hand.reshape(1, 1), cv::NORM_INF), 0.0);
}

TEST(XFeatEngines, OneDnnGivesOpenCvsOutputsAndKeypointsOnARealImage) {
  if (!OneDnnNetwork::available()) GTEST_SKIP() << "built without oneDNN (libdnnl-dev)";
  if (!ffi::test::haveXFeatModel()) GTEST_SKIP() << "XFeat model not found";
  const auto images = ffi::test::sharedDir() / "datasets" / "grief_michigan" / "images";
  const cv::Mat image = cv::imread((images / "0402.png").string(), cv::IMREAD_GRAYSCALE);
  if (image.empty()) GTEST_SKIP() << "Michigan images not found";
  XFeatConfig config;
  config.model_path = ffi::test::xfeatModelPath().string();
  config.engine = XFeatEngine::OpenCv;
  XFeatExtractor opencv(config);
  config.engine = XFeatEngine::OneDnn;
  XFeatExtractor onednn(config);
  EXPECT_EQ(opencv.runtime().engine, "opencv");
  EXPECT_EQ(onednn.runtime().engine, "onednn");
  EXPECT_EQ(onednn.runtime().note, "");
  EXPECT_EQ(onednn.identity().model_sha256, opencv.identity().model_sha256);  // the same model: maps stay valid
  cv::Mat input;
  cv::resize(image, input, {XFeatExtractor::kInputWidth, XFeatExtractor::kInputHeight});
  const auto a = opencv.forward(input), b = onednn.forward(input);
  EXPECT_LT(relativeDifference(a.feats, b.feats), 1e-4);
  EXPECT_LT(relativeDifference(a.keypoints, b.keypoints), 1e-4);
  EXPECT_LT(relativeDifference(a.heatmap, b.heatmap), 1e-4);
  const ImageFeatures fa = opencv.detectAndCompute(image), fb = onednn.detectAndCompute(image);
  ASSERT_EQ(fa.keypoints.size(), fb.keypoints.size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < fa.keypoints.size(); ++i) same += fa.keypoints[i] == fb.keypoints[i];
  EXPECT_GE(same, fa.keypoints.size() * 98 / 100) << same << " of " << fa.keypoints.size() << " keypoints at the same place and rank";
}

// In a build without oneDNN: `auto` runs OpenCV and says why; `onednn` is an error naming the key.
TEST(XFeatEngines, WithoutOneDnnAutoFallsBackAndOneDnnIsAnError) {
  if (OneDnnNetwork::available()) GTEST_SKIP() << "this build has oneDNN (configure with -DFFI_WITH_ONEDNN=OFF to run this)";
  if (!ffi::test::haveXFeatModel()) GTEST_SKIP() << "XFeat model not found";
  XFeatConfig config;
  config.model_path = ffi::test::xfeatModelPath().string();
  const XFeatExtractor automatic(config);
  EXPECT_EQ(automatic.runtime().engine, "opencv");
  EXPECT_NE(automatic.runtime().note.find("libdnnl-dev"), std::string::npos) << automatic.runtime().note;
  config.engine = XFeatEngine::OneDnn;
  try {
    const XFeatExtractor onednn(config);
    ADD_FAILURE() << "engine onednn was accepted without oneDNN";
  } catch (const VisionError& e) {
    EXPECT_NE(std::string(e.what()).find("vision.xfeat.engine"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("auto or opencv"), std::string::npos) << e.what();
  }
}

// Resize by given scales uses the scale, not output over input (ONNX: x_original = (x + 0.5) / scale - 0.5):
// 5 rows by 1.5 give 7, and output row 3 reads source row 3.5 / 1.5 - 0.5 = 1.8333 (5 / 7 would give 2.0).
TEST(OneDnnNetwork, ResizeByScalesUsesTheGivenScale) {
  if (!OneDnnNetwork::available()) GTEST_SKIP() << "built without oneDNN (libdnnl-dev)";
  OnnxTensor scales;
  scales.name = "scales";
  scales.dims = {4};
  scales.data_type = OnnxTensor::kFloat;
  scales.floats = {1.f, 1.f, 1.5f, 1.f};
  OneDnnNetwork net(encodeOnnxModel({node("Resize", "resize", {"x", "", "scales"}, {"y"}, {text("mode", "linear")})},
                                    {encodeInitializer(scales)}, "x", {1, 1, 5, 1}, {"y"}),
                    "x", {1, 1, 5, 1}, 1);
  const int shape[] = {1, 1, 5, 1};
  cv::Mat x(4, shape, CV_32F);
  for (int r = 0; r < 5; ++r) x.ptr<float>()[r] = static_cast<float>(r);  // row r holds r
  const cv::Mat y = net.forward(x, {"y"}).front();
  ASSERT_EQ(y.size[2], 7);
  EXPECT_NEAR(y.ptr<float>()[3], 3.5f / 1.5f - 0.5f, 1e-5);
  EXPECT_NEAR(y.ptr<float>()[0], 0.f, 1e-6);  // (0.5 / 1.5 - 0.5) < 0: clamped to row 0
  EXPECT_NEAR(y.ptr<float>()[6], 6.5f / 1.5f - 0.5f, 1e-5);  // 3.8333 (5 / 7 would give 4.0)
}
