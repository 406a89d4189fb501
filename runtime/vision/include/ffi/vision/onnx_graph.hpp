#pragma once
// The nodes of an ONNX model's graph as editable records, every other byte of the file kept as it was.
//
// ONNX files are protocol buffers (onnx.proto: ModelProto, field 7 the GraphProto; GraphProto field 1
// the NodeProto list, field 5 the initialisers). This reads just enough of the wire format to list the
// graph's nodes (inputs, outputs, name, operator) and to write the model back with nodes removed or
// added; fields it does not interpret (weights, attributes, opset, value infos) are copied byte for
// byte. It exists to rewrite a model in memory before cv::dnn::readNetFromONNX reads it
// (xfeat_graph_rewrite.hpp), so the shared model file itself is never copied or changed, and to read
// the attributes and weights that the oneDNN runner needs (onednn_network.hpp).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ffi::vision {

struct OnnxNode {
  std::vector<std::string> inputs, outputs;
  std::string name, op_type;
  std::string encoded;  // the NodeProto's bytes as read (or as built): what serialize() writes
};

struct OnnxModel {
  std::string model_other_fields;         // ModelProto fields other than the graph, encoded, in file order
  std::vector<OnnxNode> nodes;            // GraphProto field 1, in order (ONNX requires topological order)
  std::string graph_other_fields;         // GraphProto fields other than nodes: name, initialisers, inputs, outputs
  std::vector<std::string> graph_outputs; // names of the graph's outputs (GraphProto field 12)
  std::vector<std::string> initializers;  // names of the graph's initialisers (GraphProto field 5)
};

// A TensorProto: an initialiser or a Constant's value. Values of FLOAT tensors are in `floats`, of
// INT64 and INT32 tensors in `ints` (from raw_data or the typed fields); other types keep no values.
struct OnnxTensor {
  static constexpr std::int32_t kFloat = 1, kInt32 = 6, kInt64 = 7;
  std::string name;
  std::vector<std::int64_t> dims;
  std::int32_t data_type = 0;
  std::vector<float> floats;
  std::vector<std::int64_t> ints;
};

// An AttributeProto of a node. `type` is onnx.proto's AttributeType (FLOAT 1, INT 2, STRING 3,
// TENSOR 4, FLOATS 6, INTS 7); the field of that type holds the value.
struct OnnxAttribute {
  static constexpr std::int64_t kFloat = 1, kInt = 2, kString = 3, kTensor = 4, kFloats = 6, kInts = 7;
  std::string name;
  std::int64_t type = 0;
  float f = 0.f;
  std::int64_t i = 0;
  std::string s;
  std::vector<OnnxTensor> t;  // TENSOR: one
  std::vector<float> floats;
  std::vector<std::int64_t> ints;
};

// Parses `bytes` as an ONNX ModelProto. Throws VisionError ("not an ONNX model: ...") on malformed
// protobuf, a missing graph or a node without an operator.
OnnxModel parseOnnxModel(std::string_view bytes);

// The model as ONNX bytes: the model's other fields, then the graph (its nodes as `model.nodes`, then
// its other fields). Protocol buffers do not depend on field order.
std::string serializeOnnxModel(const OnnxModel& model);

// The attributes of `node` (decoded from its bytes), and the graph's initialisers with their values.
// Throw VisionError ("not an ONNX model: ...") on malformed bytes, or a tensor whose values do not fit
// its dimensions.
std::vector<OnnxAttribute> parseOnnxAttributes(const OnnxNode& node);
std::vector<OnnxTensor> parseOnnxInitializers(const OnnxModel& model);

// Builders for the pieces a rewrite adds.
// A NodeProto; `int_attributes` are INT attributes, `ints_attributes` INTS attributes.
OnnxNode makeOnnxNode(std::string op_type, std::string name, std::vector<std::string> inputs,
                      std::vector<std::string> outputs,
                      const std::vector<std::pair<std::string, std::vector<std::int64_t>>>& ints_attributes = {},
                      const std::vector<std::pair<std::string, std::int64_t>>& int_attributes = {});
// A float32 TensorProto initialiser (GraphProto field 5), encoded as a graph field, ready to append to
// OnnxModel::graph_other_fields.
std::string encodeFloatInitializer(const std::string& name, const std::vector<std::int64_t>& dims,
                                   const std::vector<float>& values);
// A TensorProto (FLOAT from `floats`, INT64 or INT32 from `ints`, as raw_data), and the same as a graph
// initialiser field.
std::string encodeOnnxTensor(const OnnxTensor& tensor);
std::string encodeInitializer(const OnnxTensor& tensor);
// Adds an attribute (of the type `attribute.type` says) to a node built with makeOnnxNode.
void appendOnnxAttribute(OnnxNode& node, const OnnxAttribute& attribute);
// A whole model, for tests and tools: opset `opset` (default domain), one float32 input of `input_shape`,
// the nodes in order, the initialisers (encodeFloatInitializer), and the named outputs.
std::string encodeOnnxModel(const std::vector<OnnxNode>& nodes, const std::vector<std::string>& initializers,
                            const std::string& input, const std::vector<std::int64_t>& input_shape,
                            const std::vector<std::string>& outputs, std::int64_t opset = 11);

}  // namespace ffi::vision
