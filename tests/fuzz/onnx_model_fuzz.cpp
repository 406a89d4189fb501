// ONNX model bytes (the XFeat model file, read before OpenCV sees it): parsed, written back, and the
// unfold rewrite tried. Malformed bytes are a VisionError, never a crash, hang or read out of bounds.
#include <string_view>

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
    (void)ffi::vision::rewriteUnfoldAsConvolution(bytes);
  } catch (const ffi::vision::VisionError&) {
  }
  return 0;
}
