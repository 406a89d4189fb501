// ONNX model bytes (the XFeat model file, read before OpenCV sees it): parsed with its attributes and
// initialisers, written back, the unfold rewrite tried, and the graph built and run by the oneDNN
// runner on a small input. Malformed bytes and graphs it does not implement are a VisionError, never a
// crash, hang, read out of bounds or unbounded allocation.
#include <algorithm>
#include <string_view>
#include <vector>

#include "ffi/vision/onednn_network.hpp"
#include "ffi/vision/onnx_graph.hpp"
#include "ffi/vision/vision_error.hpp"
#include "ffi/vision/xfeat_graph_rewrite.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const ffi::vision::OnnxModel model = ffi::vision::parseOnnxModel(bytes);
    const std::string written = ffi::vision::serializeOnnxModel(model);
    // What is written back parses to the same nodes.
    if (ffi::vision::parseOnnxModel(written).nodes.size() != model.nodes.size()) __builtin_trap();
    for (const auto& node : model.nodes) (void)ffi::vision::parseOnnxAttributes(node);
    (void)ffi::vision::parseOnnxInitializers(model);
    (void)ffi::vision::rewriteUnfoldAsConvolution(bytes);
    if (ffi::vision::OneDnnNetwork::available()) {
      for (const std::string& input : {std::string("x"), std::string("input")}) {
        try {
          ffi::vision::OneDnnNetwork net(bytes, input, {1, 1, 8, 8}, 1);
          const int shape[] = {1, 1, 8, 8};
          std::vector<std::string> outputs = model.graph_outputs;  // each once: a copy per name is the caller's choice
          std::sort(outputs.begin(), outputs.end());
          outputs.erase(std::unique(outputs.begin(), outputs.end()), outputs.end());
          (void)net.forward(cv::Mat(4, shape, CV_32F, cv::Scalar(0.5)), outputs);
        } catch (const ffi::vision::VisionError&) {
        }
      }
    }
  } catch (const ffi::vision::VisionError&) {
  }
  return 0;
}
