#include "ffi/vision/onnx_graph.hpp"

#include <bit>
#include <cstring>

#include "ffi/vision/vision_error.hpp"

namespace ffi::vision {

namespace {

// Protocol buffer wire types (developers.google.com/protocol-buffers/docs/encoding).
enum WireType : int { kVarint = 0, kFixed64 = 1, kLengthDelimited = 2, kFixed32 = 5 };
constexpr std::uint64_t kMaxFieldNumber = (1u << 29) - 1;

// Field numbers of onnx.proto used here.
constexpr std::uint32_t kModelGraph = 7;
constexpr std::uint32_t kGraphNode = 1, kGraphInitializer = 5, kGraphOutput = 12;
constexpr std::uint32_t kNodeInput = 1, kNodeOutput = 2, kNodeName = 3, kNodeOpType = 4, kNodeAttribute = 5;
constexpr std::uint32_t kValueInfoName = 1;
constexpr std::uint32_t kAttributeName = 1, kAttributeI = 3, kAttributeInts = 8, kAttributeType = 20;
constexpr std::int64_t kAttributeTypeInt = 2, kAttributeTypeInts = 7;
constexpr std::uint32_t kTensorDims = 1, kTensorDataType = 2, kTensorName = 8, kTensorRawData = 9;
constexpr std::int64_t kTensorFloat = 1;

[[noreturn]] void malformed(const std::string& what) { throw VisionError("not an ONNX model: " + what); }

struct Field {
  std::uint32_t number = 0;
  int wire = 0;
  std::uint64_t value = 0;    // varint fields
  std::string_view payload;   // length-delimited fields
  std::string_view whole;     // key and value as in the input
};

class WireReader {
 public:
  explicit WireReader(std::string_view bytes) : bytes_(bytes) {}
  bool next(Field& field) {
    if (pos_ >= bytes_.size()) return false;
    const std::size_t start = pos_;
    const std::uint64_t key = varint();
    if ((key >> 3) > kMaxFieldNumber) malformed("field number above 2^29 - 1 at byte " + std::to_string(start));
    field.number = static_cast<std::uint32_t>(key >> 3);
    field.wire = static_cast<int>(key & 7);
    if (field.number == 0) malformed("field number 0 at byte " + std::to_string(start));
    switch (field.wire) {
      case kVarint: field.value = varint(); break;
      case kFixed64: skip(8); break;
      case kFixed32: skip(4); break;
      case kLengthDelimited: {
        const std::uint64_t length = varint();
        if (length > bytes_.size() - pos_) malformed("a field runs past the end (byte " + std::to_string(start) + ")");
        field.payload = bytes_.substr(pos_, static_cast<std::size_t>(length));
        pos_ += static_cast<std::size_t>(length);
        break;
      }
      default: malformed("wire type " + std::to_string(field.wire) + " at byte " + std::to_string(start));
    }
    field.whole = bytes_.substr(start, pos_ - start);
    return true;
  }

 private:
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (pos_ >= bytes_.size()) malformed("a number runs past the end");
      const auto b = static_cast<std::uint8_t>(bytes_[pos_++]);
      v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
      if ((b & 0x80) == 0) return v;
    }
    malformed("a number longer than 10 bytes");
  }
  void skip(std::size_t n) {
    if (n > bytes_.size() - pos_) malformed("a fixed-size field runs past the end");
    pos_ += n;
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

void putVarint(std::string& out, std::uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
}
void putKey(std::string& out, std::uint32_t number, int wire) { putVarint(out, (static_cast<std::uint64_t>(number) << 3) | static_cast<unsigned>(wire)); }
void putBytes(std::string& out, std::uint32_t number, std::string_view bytes) {
  putKey(out, number, kLengthDelimited);
  putVarint(out, bytes.size());
  out.append(bytes);
}
void putInt(std::string& out, std::uint32_t number, std::int64_t v) {
  putKey(out, number, kVarint);
  putVarint(out, static_cast<std::uint64_t>(v));  // two's complement, as protobuf encodes int64
}

OnnxNode parseNode(std::string_view bytes) {
  OnnxNode node;
  node.encoded = std::string(bytes);
  WireReader r(bytes);
  Field f;
  while (r.next(f)) {
    if (f.wire != kLengthDelimited) continue;
    switch (f.number) {
      case kNodeInput: node.inputs.emplace_back(f.payload); break;
      case kNodeOutput: node.outputs.emplace_back(f.payload); break;
      case kNodeName: node.name = std::string(f.payload); break;
      case kNodeOpType: node.op_type = std::string(f.payload); break;
      default: break;
    }
  }
  if (node.op_type.empty()) malformed("a graph node without an operator (node '" + node.name + "')");
  return node;
}

}  // namespace

OnnxModel parseOnnxModel(std::string_view bytes) {
  OnnxModel model;
  bool have_graph = false;
  WireReader top(bytes);
  Field f;
  while (top.next(f)) {
    if (f.number != kModelGraph || f.wire != kLengthDelimited) {
      model.model_other_fields.append(f.whole);
      continue;
    }
    if (have_graph) malformed("two graphs");
    have_graph = true;
    WireReader graph(f.payload);
    Field g;
    while (graph.next(g)) {
      if (g.number == kGraphNode && g.wire == kLengthDelimited) {
        model.nodes.push_back(parseNode(g.payload));
        continue;
      }
      if (g.number == kGraphInitializer && g.wire == kLengthDelimited) {
        WireReader tensor(g.payload);
        Field t;
        while (tensor.next(t)) {
          if (t.number == kTensorName && t.wire == kLengthDelimited) model.initializers.emplace_back(t.payload);
        }
      }
      if (g.number == kGraphOutput && g.wire == kLengthDelimited) {
        WireReader info(g.payload);
        Field v;
        while (info.next(v)) {
          if (v.number == kValueInfoName && v.wire == kLengthDelimited) model.graph_outputs.emplace_back(v.payload);
        }
      }
      model.graph_other_fields.append(g.whole);
    }
  }
  if (!have_graph) malformed("no graph (ModelProto field 7)");
  if (model.nodes.empty()) malformed("a graph without nodes");
  return model;
}

std::string serializeOnnxModel(const OnnxModel& model) {
  std::string graph;
  for (const OnnxNode& node : model.nodes) putBytes(graph, kGraphNode, node.encoded);
  graph += model.graph_other_fields;
  std::string out = model.model_other_fields;
  putBytes(out, kModelGraph, graph);
  return out;
}

OnnxNode makeOnnxNode(std::string op_type, std::string name, std::vector<std::string> inputs, std::vector<std::string> outputs,
                      const std::vector<std::pair<std::string, std::vector<std::int64_t>>>& ints_attributes,
                      const std::vector<std::pair<std::string, std::int64_t>>& int_attributes) {
  OnnxNode node;
  for (const auto& in : inputs) putBytes(node.encoded, kNodeInput, in);
  for (const auto& out : outputs) putBytes(node.encoded, kNodeOutput, out);
  putBytes(node.encoded, kNodeName, name);
  putBytes(node.encoded, kNodeOpType, op_type);
  for (const auto& [attribute, values] : ints_attributes) {
    std::string a;
    putBytes(a, kAttributeName, attribute);
    for (const std::int64_t v : values) putInt(a, kAttributeInts, v);
    putInt(a, kAttributeType, kAttributeTypeInts);
    putBytes(node.encoded, kNodeAttribute, a);
  }
  for (const auto& [attribute, value] : int_attributes) {
    std::string a;
    putBytes(a, kAttributeName, attribute);
    putInt(a, kAttributeI, value);
    putInt(a, kAttributeType, kAttributeTypeInt);
    putBytes(node.encoded, kNodeAttribute, a);
  }
  node.inputs = std::move(inputs);
  node.outputs = std::move(outputs);
  node.name = std::move(name);
  node.op_type = std::move(op_type);
  return node;
}

std::string encodeFloatInitializer(const std::string& name, const std::vector<std::int64_t>& dims, const std::vector<float>& values) {
  std::string tensor;
  for (const std::int64_t d : dims) putInt(tensor, kTensorDims, d);
  putInt(tensor, kTensorDataType, kTensorFloat);
  putBytes(tensor, kTensorName, name);
  std::string raw(values.size() * sizeof(float), '\0');  // little-endian float32, as ONNX's raw_data
  static_assert(sizeof(float) == 4 && std::endian::native == std::endian::little);
  std::memcpy(raw.data(), values.data(), raw.size());
  putBytes(tensor, kTensorRawData, raw);
  std::string field;
  putBytes(field, kGraphInitializer, tensor);
  return field;
}

}  // namespace ffi::vision
