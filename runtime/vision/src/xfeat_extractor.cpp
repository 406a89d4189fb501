#include "ffi/vision/xfeat_extractor.hpp"

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <numeric>

#include "ffi/vision/onednn_network.hpp"
#include "ffi/vision/sha256.hpp"
#include "ffi/vision/vision_error.hpp"
#include "ffi/vision/xfeat_graph_rewrite.hpp"

#ifndef FFI_DEFAULT_SHARED_DIR
#define FFI_DEFAULT_SHARED_DIR ""
#endif

namespace ffi::vision {

namespace {

const char* const kFix =
    "give the model with --model PATH (or xfeat.model_path in the configuration), set FFI_XFEAT_MODEL, or "
    "set FFI_SHARED_DIR to the folder holding models/xfeat_480x640.onnx (see the README: the file is shipped "
    "in shared/models); --features orb needs no model";

// Where keypoints may lie in the input: inside the image content, away from the edge between image and
// padding (keypoints there sit at the same place in every image and would pull the flow to zero).
cv::Rect validRegion(const ImageFit& fit, int margin) {
  const cv::Rect input(cv::Point(), fit.input_size);
  const bool pad_left = fit.content.x > 0, pad_top = fit.content.y > 0;
  const bool pad_right = fit.content.br().x < input.width, pad_bottom = fit.content.br().y < input.height;
  const int x0 = fit.content.x + (pad_left ? margin : 0), y0 = fit.content.y + (pad_top ? margin : 0);
  const int x1 = fit.content.br().x - (pad_right ? margin : 0), y1 = fit.content.br().y - (pad_bottom ? margin : 0);
  return cv::Rect(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)) & input;
}

}  // namespace

std::filesystem::path resolveXFeatModelPath(const std::string& configured) {
  if (!configured.empty()) return configured;
  if (const char* env = std::getenv("FFI_XFEAT_MODEL"); env && *env) return env;
  std::vector<std::filesystem::path> candidates;
  if (const char* shared = std::getenv("FFI_SHARED_DIR"); shared && *shared) {
    candidates.push_back(std::filesystem::path(shared) / "models" / kXFeatModelFileName);
  }
  if (*FFI_DEFAULT_SHARED_DIR) {
    candidates.push_back(std::filesystem::path(FFI_DEFAULT_SHARED_DIR) / "models" / kXFeatModelFileName);
  }
  for (const auto& candidate : candidates) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
  }
  return candidates.empty() ? std::filesystem::path(kXFeatModelFileName) : candidates.front();
}

struct XFeatExtractor::Impl {
  XFeatConfig config;
  std::filesystem::path model_path;
  std::string model_sha256;
  cv::dnn::Net net;                     // OpenCV's network: the reference, and the engine unless oneDNN runs
  std::optional<OneDnnNetwork> onednn;  // oneDNN's, when it runs (onednn_network.hpp)
  std::string fallback_reason;          // why oneDNN does not run, when it was asked for by `auto`
  bool unfold_as_convolution = false;  // the network runs with its unfold block rewritten (xfeat_graph_rewrite.hpp)
  std::vector<cv::String> output_names{"output_feats", "output_keypoints", "output_heatmap"};
};

namespace {

cv::dnn::Net loadNet(const std::string& onnx, int threads) {
  cv::dnn::Net net = cv::dnn::readNetFromONNX(onnx.data(), onnx.size());
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  cv::setNumThreads(threads);
  return net;
}

// The network's input: the grey image as float 0..1, shaped 1 x 1 x H x W.
cv::Mat inputBlob(const cv::Mat& input_grey) {
  cv::Mat blob;
  input_grey.convertTo(blob, CV_32F, 1.0 / 255.0);
  const int shape[] = {1, 1, input_grey.rows, input_grey.cols};
  return blob.reshape(1, 4, shape);
}

std::vector<cv::Mat> runNet(cv::dnn::Net& net, const cv::Mat& input_grey, const std::vector<cv::String>& output_names) {
  net.setInput(inputBlob(input_grey), "input");
  std::vector<cv::Mat> outs;
  net.forward(outs, output_names);
  if (outs.size() != 3) throw std::runtime_error("expected 3 outputs, got " + std::to_string(outs.size()));
  return outs;
}

// Whether two runs' outputs have the same shapes, are finite, and agree to 1e-5 of their largest value
// (the rewrite is exact: the tests find a difference of 0; the tolerance only spares a false alarm).
bool sameOutputs(const std::vector<cv::Mat>& a, const std::vector<cv::Mat>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size != b[i].size || a[i].type() != b[i].type()) return false;
    if (!cv::checkRange(a[i]) || !cv::checkRange(b[i])) return false;  // NaN or infinity (NORM_INF skips NaN)
    const double scale = 1.0 + cv::norm(a[i].reshape(1, 1), cv::NORM_INF);
    if (!(cv::norm(a[i].reshape(1, 1), b[i].reshape(1, 1), cv::NORM_INF) <= 1e-5 * scale)) return false;
  }
  return true;
}

// The largest difference between two runs' outputs relative to the larger's range (1 + its largest
// absolute value), or infinity when shapes differ or a value is not finite.
double outputDifference(const std::vector<cv::Mat>& a, const std::vector<cv::Mat>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size != b[i].size || a[i].type() != b[i].type()) return std::numeric_limits<double>::infinity();
    if (!cv::checkRange(a[i]) || !cv::checkRange(b[i])) return std::numeric_limits<double>::infinity();
    const double scale = 1.0 + cv::norm(a[i].reshape(1, 1), cv::NORM_INF);
    worst = std::max(worst, cv::norm(a[i].reshape(1, 1), b[i].reshape(1, 1), cv::NORM_INF) / scale);
  }
  return worst;
}

// oneDNN sums each convolution in another order than OpenCV: on the probe the outputs differ by about
// 1e-6 of their range (xfeat_engine_test.cpp). A hundred times that still means the same network;
// a wrong layer or a misread weight differs by orders of magnitude more.
constexpr double kEngineTolerance = 1e-4;

}  // namespace

XFeatExtractor::XFeatExtractor(XFeatConfig config) : impl_(std::make_unique<Impl>()) {
  impl_->config = std::move(config);
  const XFeatConfig& c = impl_->config;
  if (c.top_k < 1 || c.nms_size < 1 || c.nms_size % 2 == 0 || c.threads < 1 || c.detection_threshold < 0.f) {
    throw VisionError("xfeat configuration: top_k, threads must be >= 1, nms_size odd >= 1, detection_threshold >= 0");
  }
  const auto path = resolveXFeatModelPath(c.model_path);
  impl_->model_path = path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw VisionError("XFeat model not found: " + path.string() + " (" + kFix + ")");
  }
  std::string onnx;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw VisionError("XFeat model " + path.string() + " cannot be opened; " + kFix);
    onnx.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) throw VisionError("XFeat model " + path.string() + " could not be read to its end; " + kFix);
  }
  try {
    impl_->net = loadNet(onnx, c.threads);
  } catch (const cv::Exception& e) {
    throw VisionError("XFeat model " + path.string() + " is not a loadable ONNX network (" + e.msg.substr(0, 200) +
                      "); " + kFix);
  }
  if (impl_->net.empty()) throw VisionError("XFeat model " + path.string() + " holds no network; " + kFix);
  // Probe once with a 640x480 input: the outputs must have XFeat's names and shapes.
  cv::Mat probe(kInputHeight, kInputWidth, CV_8UC1);
  cv::RNG probe_rng(0x5eedULL);  // not cv::theRNG(): loading a model must not change the caller's random draws
  probe_rng.fill(probe, cv::RNG::UNIFORM, 0, 255);
  std::vector<cv::Mat> reference;
  try {
    reference = runNet(impl_->net, probe, impl_->output_names);
    decode({reference[0], reference[1], reference[2]}, {});
  } catch (const std::exception& e) {
    throw VisionError("XFeat model " + path.string() + " does not behave like xfeat_480x640.onnx (input [1, 1, 480, 640], "
                      "outputs output_feats/output_keypoints/output_heatmap): " + std::string(e.what()).substr(0, 300) +
                      "; " + kFix);
  }
  // The unfold block as one convolution, kept only if the rewritten network gives the probe's outputs.
  std::optional<UnfoldRewrite> rewrite;
  try {
    rewrite = rewriteUnfoldAsConvolution(onnx);
  } catch (const std::exception&) {
    // Not rewritable: the model as it is works (probed above).
  }
  if (c.unfold_as_convolution && rewrite) {
    try {
      cv::dnn::Net rewritten = loadNet(rewrite->onnx, c.threads);
      if (sameOutputs(reference, runNet(rewritten, probe, impl_->output_names))) {
        impl_->net = std::move(rewritten);
        impl_->unfold_as_convolution = true;
      }
    } catch (const std::exception&) {
      // The rewrite is only a speed-up. unfoldAsConvolution() says which network runs (vision_benchmark prints it).
    }
  }
  // oneDNN runs the rewritten graph (it has no Slice or Transpose of tensors), checked against OpenCV's outputs.
  if (c.engine != XFeatEngine::OpenCv) {
    std::string why;
    if (!OneDnnNetwork::available()) {
      why = "this build has no oneDNN (install libdnnl-dev and configure again)";
    } else if (!rewrite) {
      why = "the model's unfold block could not be rewritten, and oneDNN runs only the rewritten graph";
    } else {
      try {
        OneDnnNetwork net(rewrite->onnx, "input", {1, 1, kInputHeight, kInputWidth}, c.threads);
        const std::vector<std::string> names(impl_->output_names.begin(), impl_->output_names.end());
        const double difference = outputDifference(reference, net.forward(inputBlob(probe), names));
        if (difference <= kEngineTolerance) {
          impl_->onednn.emplace(std::move(net));
          impl_->net = cv::dnn::Net();  // OpenCV's network is no longer needed
        } else {
          why = "its outputs differ from OpenCV's on the probe image by " + std::to_string(difference) + " of their range (at most " +
                std::to_string(kEngineTolerance) + " allowed)";
        }
      } catch (const std::exception& e) {
        why = e.what();
      }
    }
    if (!impl_->onednn) {
      if (c.engine == XFeatEngine::OneDnn) {
        throw VisionError("vision.xfeat.engine is onednn, but oneDNN cannot run XFeat model " + path.string() + ": " + why +
                          "; set vision.xfeat.engine to auto or opencv");
      }
      impl_->fallback_reason = why;
    }
  }
  impl_->model_sha256 = sha256Hex(onnx.data(), onnx.size());  // of the bytes loaded, not a second read
}

XFeatExtractor::~XFeatExtractor() = default;

bool XFeatExtractor::unfoldAsConvolution() const { return impl_->unfold_as_convolution; }
std::string XFeatExtractor::engineName() const { return impl_->onednn ? "onednn" : "opencv"; }
std::string XFeatExtractor::engineFallbackReason() const { return impl_->fallback_reason; }

XFeatExtractor::NetworkOutputs XFeatExtractor::forward(const cv::Mat& input_grey) {
  if (impl_->onednn) {
    static const std::vector<std::string> kOutputs{"output_feats", "output_keypoints", "output_heatmap"};
    const std::vector<cv::Mat> outs = impl_->onednn->forward(inputBlob(input_grey), kOutputs);
    return {outs[0], outs[1], outs[2]};
  }
  const std::vector<cv::Mat> outs = runNet(impl_->net, input_grey, impl_->output_names);
  return {outs[0], outs[1], outs[2]};
}

XFeatKeypoints XFeatExtractor::decode(const NetworkOutputs& outputs, const cv::Rect& valid_region) const {
  XFeatDecodeConfig d;
  d.top_k = impl_->config.top_k;
  d.detection_threshold = impl_->config.detection_threshold;
  d.nms_size = impl_->config.nms_size;
  d.valid_region = valid_region;
  return decodeXFeat(outputs.feats, outputs.keypoints, outputs.heatmap, {kInputWidth, kInputHeight}, d);
}

ImageFeatures XFeatExtractor::detectAndCompute(const cv::Mat& image) {
  ImageFeatures features;
  features.kind = DescriptorKind::Float;
  features.image_size = image.size();
  features.descriptors.create(0, 64, CV_32F);
  if (isFeaturelessImage(image)) return features;
  const cv::Mat grey = toGrey8(image);
  const cv::Size input_size(kInputWidth, kInputHeight);
  const std::vector<ImageFit> fits = impl_->config.fit == FitMode::Tiles
                                         ? computeTiles(grey.size(), input_size)
                                         : std::vector<ImageFit>{computeFit(grey.size(), input_size, impl_->config.fit)};
  // Candidates of every tile, in image coordinates, then the best top_k of all of them.
  std::vector<cv::Point2f> points;
  std::vector<float> scores;
  std::vector<cv::Mat> rows;
  for (const ImageFit& fit : fits) {
    const NetworkOutputs out = forward(applyFit(grey, fit));
    XFeatKeypoints kp = decode(out, validRegion(fit, impl_->config.padding_margin_px));
    for (std::size_t i = 0; i < kp.points.size(); ++i) {
      const cv::Point2f p = fit.toImage(kp.points[i]);
      if (p.x < fit.own_x_min || p.x >= fit.own_x_max) continue;
      points.push_back(p);
      scores.push_back(kp.scores[i]);
      rows.push_back(kp.descriptors.row(static_cast<int>(i)));
    }
  }
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  order.resize(std::min(order.size(), static_cast<std::size_t>(impl_->config.top_k)));
  features.descriptors.create(static_cast<int>(order.size()), 64, CV_32F);
  for (std::size_t k = 0; k < order.size(); ++k) {
    features.keypoints.push_back(points[order[k]]);
    features.scores.push_back(scores[order[k]]);
    rows[order[k]].copyTo(features.descriptors.row(static_cast<int>(k)));
  }
  return features;
}

FeatureExtractor::Runtime XFeatExtractor::runtime() const {
  return {engineName(), impl_->fallback_reason.empty() ? "" : "XFeat runs on OpenCV's DNN, not oneDNN: " + impl_->fallback_reason};
}

ExtractorIdentity XFeatExtractor::identity() const {
  return {"xfeat", impl_->model_sha256, {kInputWidth, kInputHeight}, impl_->config.top_k};
}

}  // namespace ffi::vision
