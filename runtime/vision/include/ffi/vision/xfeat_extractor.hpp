#pragma once
// XFeat (Potje et al., CVPR 2024) with the ONNX export of ../shared/models, on oneDNN
// (onednn_network.hpp) or OpenCV's DNN.

#include <filesystem>
#include <memory>
#include <string>

#include "ffi/vision/feature_extractor.hpp"
#include "ffi/vision/image_fit.hpp"
#include "ffi/vision/xfeat_decoder.hpp"

namespace ffi::vision {

// Which library runs the network. Auto: oneDNN when this build has it and its outputs agree with
// OpenCV's on a probe image at load, else OpenCV. OneDnn: the same, but a failure is an error.
enum class XFeatEngine { Auto, OneDnn, OpenCv };

struct XFeatConfig {
  // ONNX model file. Empty: $FFI_XFEAT_MODEL, then $FFI_SHARED_DIR/models/xfeat_480x640.onnx, then the
  // shared folder the build was configured with (FFI_SHARED_DIR in CMake).
  std::string model_path;
  int top_k = 1000;                   // keypoint budget per image
  float detection_threshold = 0.05f;  // minimum keypoint probability
  int nms_size = 5;                   // non-maximum-suppression window (pixels of the network input)
  int threads = 2;                    // threads for the network (OpenCV's: process-wide; oneDNN's: per call)
  FitMode fit = FitMode::Letterbox;   // how other image sizes are brought to 640x480
  int padding_margin_px = 8;          // keypoints closer than this to letterbox padding are dropped
  bool unfold_as_convolution = true;  // run the export's 8x8 unfold block as one convolution (same outputs, faster)
  XFeatEngine engine = XFeatEngine::Auto;  // oneDNN or OpenCV's DNN (a local setting: not a feature's definition)
};

inline constexpr const char* kXFeatModelFileName = "xfeat_480x640.onnx";

// Where the model is looked for, in order; the first existing file wins. `configured` may be empty.
std::filesystem::path resolveXFeatModelPath(const std::string& configured);

class XFeatExtractor final : public FeatureExtractor {
 public:
  // Loads and checks the model: a missing file, a file that is not ONNX, or a network whose outputs do
  // not have XFeat's shapes for a 640x480 input throws VisionError naming the path and the fix.
  explicit XFeatExtractor(XFeatConfig config);
  ~XFeatExtractor() override;

  ImageFeatures detectAndCompute(const cv::Mat& image) override;
  ExtractorIdentity identity() const override;
  Runtime runtime() const override;  // {"onednn" or "opencv", why oneDNN does not run when it was asked for}

  // The two halves of detectAndCompute, for benchmarks: network forward on a fitted 640x480 grey
  // input, and post-processing of its outputs.
  struct NetworkOutputs {
    cv::Mat feats, keypoints, heatmap;
  };
  NetworkOutputs forward(const cv::Mat& input_grey);
  XFeatKeypoints decode(const NetworkOutputs& outputs, const cv::Rect& valid_region) const;

  // Whether the network runs with its unfold block as one convolution (xfeat_graph_rewrite.hpp): asked
  // for by the configuration, found in the graph, and giving the original network's outputs on a probe.
  bool unfoldAsConvolution() const;
  // The library that runs the network: "onednn" or "opencv"; and, when Auto fell back to OpenCV, why.
  std::string engineName() const;
  std::string engineFallbackReason() const;

  static constexpr int kInputWidth = 640;
  static constexpr int kInputHeight = 480;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ffi::vision
