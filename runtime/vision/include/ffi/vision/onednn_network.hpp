#pragma once
// A convolutional ONNX network run on oneDNN (Intel's primitives for deep learning, Debian's libdnnl).
//
// Why: OpenCV 4.6's DNN runs XFeat's 3x3 convolutions at about 115 GFLOP/s on this machine's 2 cores;
// oneDNN's just-in-time kernels (brgconv) run the same layers 2 to 4 times faster (docs/vision.md,
// session 36). The network's compute is most of the repeat loop's cycle.
//
// What it runs: the graph's nodes in file order (ONNX requires topological order), with every shape
// fixed by the input shape given at construction; tensors are kept channels-last (NHWC), float32.
//   Conv             groups 1, any kernel, stride, padding and dilation (auto_pad NOTSET); a Relu that
//                    is the only reader of its output is fused into it
//   Relu, Sigmoid    elementwise
//   Add              two tensors of the same shape
//   AveragePool      2-D, ceil_mode 0, with or without count_include_pad
//   Resize           mode "linear" over height and width, coordinate_transformation_mode half_pixel,
//                    pytorch_half_pixel, align_corners or asymmetric; sizes or scales
//   InstanceNormalization, ReduceMean over the channels (keepdims 1)
//   Constant, Shape, Slice, Concat, Identity on constants: folded while building (static shapes)
// Any other operator or attribute value: VisionError naming the node, before anything runs. The caller
// (XFeatExtractor) then keeps OpenCV's DNN.
//
// It does not reproduce OpenCV's numbers bit for bit: convolutions sum in another order (differences
// of about 1e-6 of an output's range). XFeatExtractor runs both on a probe image and keeps this engine
// only when they agree (xfeat_extractor.cpp).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

namespace ffi::vision {

class OneDnnNetwork {
 public:
  // Whether this build has oneDNN (CMake found Debian's libdnnl-dev). Without it the constructor throws.
  static bool available();

  // Builds the network for one input `input` of shape `input_shape` (N, C, H, W; N = 1) and the
  // graph's outputs. `threads`: OpenMP threads for oneDNN's primitives (>= 1). Throws VisionError when
  // the bytes are not ONNX, the graph uses what this runner does not implement (naming the node), or a
  // weight does not fit its layer.
  OneDnnNetwork(std::string_view onnx_bytes, const std::string& input, const std::vector<int>& input_shape, int threads);
  ~OneDnnNetwork();
  OneDnnNetwork(OneDnnNetwork&&) noexcept;
  OneDnnNetwork& operator=(OneDnnNetwork&&) noexcept;

  // Runs the network on `input` (a 4-D CV_32F blob, N C H W, of the shape given at construction) and
  // returns the named outputs as 4-D CV_32F blobs (N C H W). Throws VisionError for a wrong input or an
  // unknown output name.
  std::vector<cv::Mat> forward(const cv::Mat& input, const std::vector<std::string>& outputs);

  // The operators the graph's nodes use that ran as oneDNN primitives, and those run by this file's own
  // loops (for vision_benchmark's report): e.g. "28 Conv (23 with Relu)".
  std::string summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ffi::vision
