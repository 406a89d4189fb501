// The ONNX graph reader/writer and XFeat's unfold block as one convolution: found by structure, the same
// outputs as the graph it replaces, left alone where the graph has no such block, and refusing bytes
// that are not ONNX.

#include <gtest/gtest.h>

#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>
#include <iterator>

#include "ffi/vision/onnx_graph.hpp"
#include "ffi/vision/vision_error.hpp"
#include "ffi/vision/xfeat_extractor.hpp"
#include "ffi/vision/xfeat_graph_rewrite.hpp"
#include "shared_data.hpp"
#include "temp_dir.hpp"
#include "tiny_onnx.hpp"

using namespace ffi::vision;

namespace {

std::string readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string identityModel() {
  ffi::test::TempDir dir;
  const auto path = dir / "identity.onnx";
  ffi::test::writeIdentityOnnx(path.string(), {1, 1, 16, 16});
  return readBytes(path);
}

// x -> Slice, Slice -> Concat -> y -> Conv -> z: a data-movement block in front of a convolution (the
// shape of XFeat's unfold, without being one). With `side_reader`, a Relu also reads the first slice.
OnnxModel blockInFrontOfAConv(bool side_reader) {
  OnnxModel m;
  m.model_other_fields = ffi::test::onnx_detail::number(1, 7) +
                         ffi::test::onnx_detail::bytes(8, ffi::test::onnx_detail::number(2, 11));
  m.nodes.push_back(makeOnnxNode("Slice", "s0", {"x", "starts0", "ends0"}, {"a"}));
  m.nodes.push_back(makeOnnxNode("Slice", "s1", {"x", "starts1", "ends1"}, {"b"}));
  if (side_reader) m.nodes.push_back(makeOnnxNode("Relu", "side", {"a"}, {"side_out"}));
  m.nodes.push_back(makeOnnxNode("Concat", "cat", {"a", "b"}, {"y"}, {}, {{"axis", 1}}));
  m.nodes.push_back(makeOnnxNode("Conv", "conv", {"y", "w"}, {"z"}, {{"kernel_shape", {1, 1}}}));
  for (const std::string name : {"starts0", "ends0", "starts1", "ends1", "w"}) {
    m.graph_other_fields += encodeFloatInitializer(name, {1}, {0.f});
    m.initializers.push_back(name);
  }
  return m;
}

}  // namespace

TEST(OnnxGraph, ReadsTheNodesAndWritesAModelThatStillLoads) {
  const std::string bytes = identityModel();
  const OnnxModel model = parseOnnxModel(bytes);
  ASSERT_EQ(model.nodes.size(), 1u);
  EXPECT_EQ(model.nodes[0].op_type, "Identity");
  EXPECT_EQ(model.nodes[0].inputs, std::vector<std::string>{"input"});
  EXPECT_EQ(model.graph_outputs, std::vector<std::string>{"output"});
  const std::string written = serializeOnnxModel(model);
  EXPECT_EQ(written.size(), bytes.size());
  const OnnxModel again = parseOnnxModel(written);
  ASSERT_EQ(again.nodes.size(), 1u);
  EXPECT_EQ(again.nodes[0].encoded, model.nodes[0].encoded);
  EXPECT_NO_THROW(cv::dnn::readNetFromONNX(written.data(), written.size()));
}

TEST(OnnxGraph, RefusesBytesThatAreNotOnnx) {
  EXPECT_THROW(parseOnnxModel("this is not a network\n"), VisionError);
  EXPECT_THROW(parseOnnxModel(""), VisionError);  // no graph
  const std::string bytes = identityModel();
  // Cut inside the graph field: the length says more bytes follow than there are.
  EXPECT_THROW(parseOnnxModel(std::string_view(bytes).substr(0, bytes.size() - 8)), VisionError);
  try {
    parseOnnxModel("this is not a network\n");
    ADD_FAILURE() << "no error";
  } catch (const VisionError& e) {
    EXPECT_NE(std::string(e.what()).find("not an ONNX model"), std::string::npos) << e.what();
  }
  // A field number above protobuf's 2^29 - 1 (here 2^32 + 7, which would wrap to the graph's 7).
  std::string huge_field;
  std::uint64_t key = (((std::uint64_t{1} << 32) + 7) << 3) | 2;
  for (; key >= 0x80; key >>= 7) huge_field.push_back(static_cast<char>((key & 0x7f) | 0x80));
  huge_field.push_back(static_cast<char>(key));
  huge_field.push_back('\0');  // an empty payload
  EXPECT_THROW(parseOnnxModel(huge_field), VisionError);
  EXPECT_THROW(rewriteUnfoldAsConvolution("\x0a\xff\xff"), VisionError);
}

TEST(UnfoldRewrite, LeavesAGraphWithoutTheBlockAlone) {
  EXPECT_FALSE(rewriteUnfoldAsConvolution(identityModel()).has_value());
}

TEST(UnfoldRewrite, ReplacesADataMovementBlockInFrontOfAConvolution) {
  const auto rewrite = rewriteUnfoldAsConvolution(serializeOnnxModel(blockInFrontOfAConv(false)));
  ASSERT_TRUE(rewrite.has_value());
  EXPECT_EQ(rewrite->source_tensor, "x");
  EXPECT_EQ(rewrite->unfolded_tensor, "y");
  EXPECT_EQ(rewrite->nodes_removed, 3u);
  const OnnxModel out = parseOnnxModel(rewrite->onnx);
  ASSERT_EQ(out.nodes.size(), 2u);
  EXPECT_EQ(out.nodes[0].op_type, "Conv");
  EXPECT_EQ(out.nodes[0].inputs[0], "x");
  EXPECT_EQ(out.nodes[0].outputs, std::vector<std::string>{"y"});
  EXPECT_EQ(out.nodes[1].name, "conv");  // the convolution that read the block still reads its tensor
  EXPECT_EQ(out.initializers.size(), 6u);  // the one-hot kernel added
}

// Without the XFeat model: the rewritten graph loads in OpenCV and its convolution is the space to depth
// XFeat's keypoint head expects (channel 8 dy + dx of cell (y, x) = pixel (8y + dy, 8x + dx)). A 16x16
// input, the block in front of an identity 1x1 convolution of 64 channels, so the graph's output is the
// unfolded tensor itself.
TEST(UnfoldRewrite, TheConvolutionLoadsInOpenCvAndRearrangesPixelsAsXFeatsUnfold) {
  using ffi::test::onnx_detail::bytes;
  using ffi::test::onnx_detail::valueInfo;
  OnnxModel m = blockInFrontOfAConv(false);
  m.graph_other_fields.clear();
  m.initializers.clear();
  for (const std::string name : {"starts0", "ends0", "starts1", "ends1"}) {
    m.graph_other_fields += encodeFloatInitializer(name, {1}, {0.f});
    m.initializers.push_back(name);
  }
  std::vector<float> identity(64 * 64, 0.f);
  for (int c = 0; c < 64; ++c) identity[static_cast<std::size_t>(c) * 64 + static_cast<std::size_t>(c)] = 1.f;
  m.graph_other_fields += encodeFloatInitializer("w", {64, 64, 1, 1}, identity);
  m.initializers.push_back("w");
  m.graph_other_fields += bytes(11, valueInfo("x", {1, 1, 16, 16})) + bytes(12, valueInfo("z", {1, 64, 2, 2}));
  const auto rewrite = rewriteUnfoldAsConvolution(serializeOnnxModel(m));
  ASSERT_TRUE(rewrite.has_value());
  cv::dnn::Net net;
  ASSERT_NO_THROW(net = cv::dnn::readNetFromONNX(rewrite->onnx.data(), rewrite->onnx.size()));
  cv::Mat x(16, 16, CV_32F);
  for (int i = 0; i < 256; ++i) x.at<float>(i / 16, i % 16) = static_cast<float>(i);
  const int shape[] = {1, 1, 16, 16};
  net.setInput(x.reshape(1, 4, shape));
  const cv::Mat z = net.forward();
  ASSERT_EQ(z.total(), 64u * 2u * 2u);
  const float* out = z.ptr<float>();
  for (int c = 0; c < 64; ++c) {
    for (int cy = 0; cy < 2; ++cy) {
      for (int cx = 0; cx < 2; ++cx) {
        const float expected = x.at<float>(8 * cy + c / 8, 8 * cx + c % 8);
        EXPECT_EQ(out[(c * 2 + cy) * 2 + cx], expected) << "channel " << c << " cell " << cy << "," << cx;
      }
    }
  }
}

TEST(UnfoldRewrite, KeepsABlockWhoseIntermediateResultsAreReadElsewhere) {
  EXPECT_FALSE(rewriteUnfoldAsConvolution(serializeOnnxModel(blockInFrontOfAConv(true))).has_value());
}

TEST(UnfoldRewrite, XFeatsBlockAsOneConvolutionGivesTheSameOutputsOnARealImage) {
  if (!ffi::test::haveXFeatModel()) GTEST_SKIP() << "XFeat model not found";
  const std::string bytes = readBytes(ffi::test::xfeatModelPath());
  const auto rewrite = rewriteUnfoldAsConvolution(bytes);
  ASSERT_TRUE(rewrite.has_value());
  EXPECT_EQ(rewrite->source_tensor, "/norm/InstanceNormalization_output_0");  // the normalised image
  EXPECT_GT(rewrite->nodes_removed, 500u);
  cv::dnn::Net original = cv::dnn::readNetFromONNX(bytes.data(), bytes.size());
  cv::dnn::Net rewritten = cv::dnn::readNetFromONNX(rewrite->onnx.data(), rewrite->onnx.size());
  const auto image_path = ffi::test::sharedDir() / "datasets" / "grief_michigan" / "images";
  ASSERT_TRUE(std::filesystem::is_directory(image_path)) << image_path;
  cv::Mat image;
  for (const auto& entry : std::filesystem::directory_iterator(image_path)) {
    image = cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE);
    if (!image.empty()) break;
  }
  ASSERT_FALSE(image.empty()) << "no image in " << image_path;
  cv::resize(image, image, {640, 480});
  cv::Mat blob;
  image.convertTo(blob, CV_32F, 1.0 / 255.0);
  const int shape[] = {1, 1, 480, 640};
  const std::vector<cv::String> names{"output_feats", "output_keypoints", "output_heatmap"};
  std::vector<cv::Mat> a, b;
  original.setInput(blob.reshape(1, 4, shape));
  original.forward(a, names);
  rewritten.setInput(blob.reshape(1, 4, shape));
  rewritten.forward(b, names);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(a[i].total(), b[i].total()) << names[i];
    EXPECT_GT(cv::norm(a[i].reshape(1, 1), cv::NORM_INF), 0.0) << names[i];
    // One input times 1 plus zeros: exact, not just close.
    EXPECT_EQ(cv::norm(a[i].reshape(1, 1), b[i].reshape(1, 1), cv::NORM_INF), 0.0) << names[i];
  }
}

TEST(UnfoldRewrite, TheExtractorGivesTheSameFeaturesWithAndWithoutIt) {
  if (!ffi::test::haveXFeatModel()) GTEST_SKIP() << "XFeat model not found";
  XFeatConfig on;
  on.model_path = ffi::test::xfeatModelPath().string();
  XFeatConfig off = on;
  off.unfold_as_convolution = false;
  XFeatExtractor fast(on), plain(off);
  EXPECT_TRUE(fast.unfoldAsConvolution());
  EXPECT_FALSE(plain.unfoldAsConvolution());
  EXPECT_EQ(fast.identity().model_sha256, plain.identity().model_sha256);  // the map records the file, unchanged
  cv::Mat image(480, 640, CV_8UC1);
  cv::randu(image, 0, 255);
  cv::GaussianBlur(image, image, {5, 5}, 1.5);
  const ImageFeatures a = fast.detectAndCompute(image), b = plain.detectAndCompute(image);
  ASSERT_GT(a.keypoints.size(), 100u);
  ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) EXPECT_EQ(a.keypoints[i], b.keypoints[i]) << i;
  EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0);
}
