#include "ffi/vision/xfeat_graph_rewrite.hpp"

#include <map>
#include <set>
#include <vector>

#include "ffi/vision/onnx_graph.hpp"
#include "ffi/vision/vision_error.hpp"

namespace ffi::vision {

namespace {

bool movesDataOnly(const std::string& op) {
  static const std::set<std::string> kOps{"Slice", "Transpose", "Unsqueeze", "Squeeze", "Concat", "Reshape", "Constant"};
  return kOps.count(op) > 0;
}

// The nodes that make `tensor` from other tensors by data movement only, found backwards from its producer.
std::set<std::size_t> dataMovementClosure(const OnnxModel& model, const std::map<std::string, std::size_t>& producer,
                                          const std::string& tensor) {
  std::set<std::size_t> closure;
  std::vector<std::string> todo{tensor};
  while (!todo.empty()) {
    const std::string t = todo.back();
    todo.pop_back();
    const auto it = producer.find(t);
    if (t.empty() || it == producer.end() || !movesDataOnly(model.nodes[it->second].op_type)) continue;
    if (!closure.insert(it->second).second) continue;
    for (const std::string& in : model.nodes[it->second].inputs) todo.push_back(in);
  }
  return closure;
}

std::vector<float> oneHotKernel(int block) {
  const int channels = block * block;
  std::vector<float> w(static_cast<std::size_t>(channels) * channels, 0.f);  // [channels, 1, block, block]
  for (int c = 0; c < channels; ++c) w[static_cast<std::size_t>(c) * channels + static_cast<std::size_t>(c)] = 1.f;
  return w;  // channel c = block * dy + dx reads kernel pixel (dy, dx) = element c of its block x block window
}

// The model with the nodes `removed` (the block, its last node at index `at`) replaced by one convolution
// from `source` to `unfolded`.
UnfoldRewrite replaceBlock(OnnxModel model, std::size_t at, const std::set<std::size_t>& removed, const std::string& source,
                           const std::string& unfolded, int block) {
  UnfoldRewrite rewrite;
  rewrite.source_tensor = source;
  rewrite.unfolded_tensor = unfolded;
  rewrite.nodes_removed = removed.size();
  const std::string weight = "ffi/unfold_" + std::to_string(block) + "x" + std::to_string(block) + "/one_hot_kernel";
  const std::int64_t b = block;
  OnnxNode replacement = makeOnnxNode("Conv", "ffi/unfold_as_convolution", {rewrite.source_tensor, weight}, {unfolded},
                                      {{"kernel_shape", {b, b}}, {"strides", {b, b}}, {"pads", {0, 0, 0, 0}}, {"dilations", {1, 1}}},
                                      {{"group", 1}});
  // The convolution takes the place of the block's last node: after its source, before its readers.
  std::vector<OnnxNode> nodes;
  nodes.reserve(model.nodes.size() - removed.size() + 1);
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    if (i == at) nodes.push_back(replacement);
    if (!removed.count(i)) nodes.push_back(std::move(model.nodes[i]));
  }
  model.nodes = std::move(nodes);
  model.graph_other_fields += encodeFloatInitializer(weight, {b * b, 1, b, b}, oneHotKernel(block));
  rewrite.onnx = serializeOnnxModel(model);
  return rewrite;
}

}  // namespace

std::optional<UnfoldRewrite> rewriteUnfoldAsConvolution(std::string_view onnx_bytes, int block) {
  if (block < 1 || block > 64) throw VisionError("unfold block of " + std::to_string(block) + " px: must be 1 to 64");
  OnnxModel model = parseOnnxModel(onnx_bytes);
  std::map<std::string, std::size_t> producer;
  std::map<std::string, std::vector<std::size_t>> consumers;
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    for (const std::string& out : model.nodes[i].outputs) {
      if (out.empty()) continue;  // an optional output left out
      if (!producer.emplace(out, i).second) return std::nullopt;  // made twice: not a valid ONNX graph, left alone
    }
    for (const std::string& in : model.nodes[i].inputs) consumers[in].push_back(i);
  }
  const std::set<std::string> initializers(model.initializers.begin(), model.initializers.end());
  const std::set<std::string> graph_outputs(model.graph_outputs.begin(), model.graph_outputs.end());

  // The first convolution with such a block in front (XFeat has one: its keypoint head's).
  for (const OnnxNode& conv : model.nodes) {
    if (conv.op_type != "Conv" || conv.inputs.empty()) continue;
    const std::string unfolded = conv.inputs[0];  // a copy: `model` is handed on below
    const std::set<std::size_t> closure = dataMovementClosure(model, producer, unfolded);
    std::size_t slices = 0, concats = 0;
    std::set<std::string> sources;
    for (const std::size_t i : closure) {
      slices += model.nodes[i].op_type == "Slice";
      concats += model.nodes[i].op_type == "Concat";
      for (const std::string& in : model.nodes[i].inputs) {
        if (in.empty() || initializers.count(in)) continue;
        const auto p = producer.find(in);
        if (p == producer.end() || !closure.count(p->second)) sources.insert(in);
      }
    }
    if (slices == 0 || concats == 0 || sources.size() != 1) continue;
    // Nothing outside the block may read what it computes on the way (constants it shares are kept).
    std::set<std::size_t> removed;
    bool self_contained = true;
    for (const std::size_t i : closure) {
      bool read_outside = false;
      for (const std::string& out : model.nodes[i].outputs) {
        if (out == unfolded) continue;
        if (graph_outputs.count(out)) read_outside = true;
        for (const std::size_t c : consumers[out]) read_outside |= !closure.count(c);
      }
      if (!read_outside) {
        removed.insert(i);
      } else if (model.nodes[i].op_type != "Constant") {
        self_contained = false;
      }
    }
    if (!self_contained || graph_outputs.count(unfolded)) continue;
    const std::size_t at = producer.at(unfolded);
    const std::string source = *sources.begin();
    return replaceBlock(std::move(model), at, removed, source, unfolded, block);  // the loop ends here
  }
  return std::nullopt;
}

}  // namespace ffi::vision
