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
constexpr std::uint32_t kAttributeName = 1, kAttributeF = 2, kAttributeI = 3, kAttributeS = 4, kAttributeT = 5,
                        kAttributeFloats = 7, kAttributeInts = 8, kAttributeType = 20;
constexpr std::int64_t kAttributeTypeInt = 2, kAttributeTypeInts = 7;
constexpr std::uint32_t kTensorDims = 1, kTensorDataType = 2, kTensorFloatData = 4, kTensorInt32Data = 5,
                        kTensorInt64Data = 7, kTensorName = 8, kTensorRawData = 9;
constexpr std::int64_t kTensorFloat = 1;
constexpr std::uint32_t kModelIrVersion = 1, kModelOpsetImport = 8, kOpsetVersion = 2;
constexpr std::uint32_t kGraphName = 2, kGraphInput = 11, kValueInfoType = 2, kTypeTensor = 1, kTensorTypeElem = 1,
                        kTensorTypeShape = 2, kShapeDim = 1, kDimValue = 1;

[[noreturn]] void malformed(const std::string& what) { throw VisionError("not an ONNX model: " + what); }

struct Field {
  std::uint32_t number = 0;
  int wire = 0;
  std::uint64_t value = 0;    // varint and fixed-size fields (little-endian bits)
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
      case kFixed64: field.value = fixed(8); break;
      case kFixed32: field.value = fixed(4); break;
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
  std::uint64_t fixed(std::size_t n) {
    if (n > bytes_.size() - pos_) malformed("a fixed-size field runs past the end");
    std::uint64_t v = 0;
    for (std::size_t k = 0; k < n; ++k) v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(bytes_[pos_ + k])) << (8 * k);
    pos_ += n;
    return v;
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

float floatFromBits(std::uint64_t bits) { return std::bit_cast<float>(static_cast<std::uint32_t>(bits)); }

// A repeated scalar field: packed (one length-delimited field of varints or fixed32s) or one field per value.
void appendVarints(const Field& f, std::vector<std::int64_t>& out) {
  if (f.wire == kVarint) {
    out.push_back(static_cast<std::int64_t>(f.value));
    return;
  }
  if (f.wire != kLengthDelimited) malformed("a repeated integer field of wire type " + std::to_string(f.wire));
  const std::string_view rest = f.payload;
  std::size_t pos = 0;
  while (pos < rest.size()) {
    std::uint64_t v = 0;
    int shift = 0;
    for (;; shift += 7) {
      if (pos >= rest.size() || shift >= 64) malformed("a packed number runs past the end");
      const auto b = static_cast<std::uint8_t>(rest[pos++]);
      v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
      if ((b & 0x80) == 0) break;
    }
    out.push_back(static_cast<std::int64_t>(v));
  }
}
void appendFloats(const Field& f, std::vector<float>& out) {
  if (f.wire == kFixed32) {
    out.push_back(floatFromBits(f.value));
    return;
  }
  if (f.wire != kLengthDelimited || f.payload.size() % 4 != 0) malformed("a repeated float field that is not a multiple of 4 bytes");
  for (std::size_t k = 0; k < f.payload.size(); k += 4) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, f.payload.data() + k, 4);  // little-endian, as protobuf
    out.push_back(std::bit_cast<float>(bits));
  }
}

OnnxTensor parseTensor(std::string_view bytes) {
  OnnxTensor t;
  std::string_view raw;
  bool have_raw = false;
  WireReader r(bytes);
  Field f;
  while (r.next(f)) {
    switch (f.number) {
      case kTensorDims: appendVarints(f, t.dims); break;
      case kTensorDataType: t.data_type = static_cast<std::int32_t>(f.value); break;
      case kTensorFloatData: appendFloats(f, t.floats); break;
      case kTensorInt32Data:
      case kTensorInt64Data: appendVarints(f, t.ints); break;
      case kTensorName: t.name = std::string(f.payload); break;
      case kTensorRawData:
        raw = f.payload;
        have_raw = true;
        break;
      default: break;
    }
  }
  std::uint64_t elements = 1;
  for (const std::int64_t d : t.dims) {
    if (d < 0 || d > (1 << 30)) malformed("tensor '" + t.name + "' has a dimension of " + std::to_string(d));
    elements *= static_cast<std::uint64_t>(d);
    if (elements > (1u << 30)) malformed("tensor '" + t.name + "' has more than 2^30 elements");
  }
  if (t.data_type == OnnxTensor::kInt32) {
    for (auto& v : t.ints) v = static_cast<std::int32_t>(v);  // int32_data holds sign-extended varints
  }
  if (have_raw) {
    const std::size_t width = t.data_type == OnnxTensor::kFloat || t.data_type == OnnxTensor::kInt32 ? 4 : t.data_type == OnnxTensor::kInt64 ? 8 : 0;
    if (width != 0) {
      if (raw.size() != elements * width) {
        malformed("tensor '" + t.name + "' has " + std::to_string(raw.size()) + " bytes of data for " + std::to_string(elements) + " values");
      }
      for (std::size_t k = 0; k < raw.size(); k += width) {
        if (t.data_type == OnnxTensor::kFloat) {
          std::uint32_t bits = 0;
          std::memcpy(&bits, raw.data() + k, 4);
          t.floats.push_back(std::bit_cast<float>(bits));
        } else if (width == 4) {
          std::int32_t v = 0;
          std::memcpy(&v, raw.data() + k, 4);
          t.ints.push_back(v);
        } else {
          std::int64_t v = 0;
          std::memcpy(&v, raw.data() + k, 8);
          t.ints.push_back(v);
        }
      }
    }
  }
  const std::size_t have = t.data_type == OnnxTensor::kFloat ? t.floats.size() : t.ints.size();
  const bool typed = t.data_type == OnnxTensor::kFloat || t.data_type == OnnxTensor::kInt32 || t.data_type == OnnxTensor::kInt64;
  if (typed && have != elements) {
    malformed("tensor '" + t.name + "' has " + std::to_string(have) + " values for dimensions of " + std::to_string(elements));
  }
  return t;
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

std::string encodeOnnxTensor(const OnnxTensor& t) {
  std::string tensor;
  for (const std::int64_t d : t.dims) putInt(tensor, kTensorDims, d);
  putInt(tensor, kTensorDataType, t.data_type);
  putBytes(tensor, kTensorName, t.name);
  static_assert(sizeof(float) == 4 && std::endian::native == std::endian::little);
  std::string raw;  // little-endian, as ONNX's raw_data
  if (t.data_type == OnnxTensor::kFloat) {
    raw.resize(t.floats.size() * 4);
    if (!raw.empty()) std::memcpy(raw.data(), t.floats.data(), raw.size());
  } else if (t.data_type == OnnxTensor::kInt64) {
    raw.resize(t.ints.size() * 8);
    if (!raw.empty()) std::memcpy(raw.data(), t.ints.data(), raw.size());
  } else if (t.data_type == OnnxTensor::kInt32) {
    for (const std::int64_t v : t.ints) {
      const auto v32 = static_cast<std::int32_t>(v);
      raw.append(reinterpret_cast<const char*>(&v32), 4);
    }
  } else {
    throw VisionError("encodeOnnxTensor: tensor '" + t.name + "' has a data type this builder does not write");
  }
  putBytes(tensor, kTensorRawData, raw);
  return tensor;
}

std::string encodeInitializer(const OnnxTensor& tensor) {
  std::string field;
  putBytes(field, kGraphInitializer, encodeOnnxTensor(tensor));
  return field;
}

std::string encodeFloatInitializer(const std::string& name, const std::vector<std::int64_t>& dims, const std::vector<float>& values) {
  OnnxTensor t;
  t.name = name;
  t.dims = dims;
  t.data_type = OnnxTensor::kFloat;
  t.floats = values;
  return encodeInitializer(t);
}

std::vector<OnnxAttribute> parseOnnxAttributes(const OnnxNode& node) {
  std::vector<OnnxAttribute> out;
  WireReader r(node.encoded);
  Field f;
  while (r.next(f)) {
    if (f.number != kNodeAttribute || f.wire != kLengthDelimited) continue;
    OnnxAttribute a;
    WireReader ar(f.payload);
    Field v;
    while (ar.next(v)) {
      switch (v.number) {
        case kAttributeName: a.name = std::string(v.payload); break;
        case kAttributeF: a.f = floatFromBits(v.value); break;
        case kAttributeI: a.i = static_cast<std::int64_t>(v.value); break;
        case kAttributeS: a.s = std::string(v.payload); break;
        case kAttributeT: a.t.push_back(parseTensor(v.payload)); break;
        case kAttributeFloats: appendFloats(v, a.floats); break;
        case kAttributeInts: appendVarints(v, a.ints); break;
        case kAttributeType: a.type = static_cast<std::int64_t>(v.value); break;
        default: break;
      }
    }
    out.push_back(std::move(a));
  }
  return out;
}

std::vector<OnnxTensor> parseOnnxInitializers(const OnnxModel& model) {
  std::vector<OnnxTensor> out;
  WireReader r(model.graph_other_fields);
  Field f;
  while (r.next(f)) {
    if (f.number == kGraphInitializer && f.wire == kLengthDelimited) out.push_back(parseTensor(f.payload));
  }
  return out;
}

void appendOnnxAttribute(OnnxNode& node, const OnnxAttribute& attribute) {
  std::string a;
  putBytes(a, kAttributeName, attribute.name);
  switch (attribute.type) {
    case OnnxAttribute::kFloat: {
      putKey(a, kAttributeF, kFixed32);
      const auto bits = std::bit_cast<std::uint32_t>(attribute.f);
      for (int k = 0; k < 4; ++k) a.push_back(static_cast<char>((bits >> (8 * k)) & 0xff));
      break;
    }
    case OnnxAttribute::kInt: putInt(a, kAttributeI, attribute.i); break;
    case OnnxAttribute::kString: putBytes(a, kAttributeS, attribute.s); break;
    case OnnxAttribute::kTensor:
      if (attribute.t.size() != 1) throw VisionError("appendOnnxAttribute: tensor attribute '" + attribute.name + "' needs one tensor");
      putBytes(a, kAttributeT, encodeOnnxTensor(attribute.t.front()));
      break;
    case OnnxAttribute::kInts:
      for (const std::int64_t v : attribute.ints) putInt(a, kAttributeInts, v);
      break;
    case OnnxAttribute::kFloats: {
      std::string packed(attribute.floats.size() * 4, '\0');
      if (!packed.empty()) std::memcpy(packed.data(), attribute.floats.data(), packed.size());
      putBytes(a, kAttributeFloats, packed);
      break;
    }
    default: throw VisionError("appendOnnxAttribute: attribute '" + attribute.name + "' has a type this builder does not write");
  }
  putInt(a, kAttributeType, attribute.type);
  putBytes(node.encoded, kNodeAttribute, a);
}

std::string encodeOnnxModel(const std::vector<OnnxNode>& nodes, const std::vector<std::string>& initializers, const std::string& input,
                            const std::vector<std::int64_t>& input_shape, const std::vector<std::string>& outputs, std::int64_t opset) {
  const auto valueInfo = [](const std::string& name, const std::vector<std::int64_t>* shape) {
    std::string info;
    putBytes(info, kValueInfoName, name);
    std::string tensor_type;
    putInt(tensor_type, kTensorTypeElem, kTensorFloat);
    std::string dims;  // outputs: a shape of unknown rank (an empty TensorShapeProto), as OpenCV's importer wants one
    if (shape) {
      for (const std::int64_t d : *shape) {
        std::string dim;
        putInt(dim, kDimValue, d);
        putBytes(dims, kShapeDim, dim);
      }
    }
    putBytes(tensor_type, kTensorTypeShape, dims);
    std::string type;
    putBytes(type, kTypeTensor, tensor_type);
    putBytes(info, kValueInfoType, type);
    return info;
  };
  std::string graph;
  for (const OnnxNode& node : nodes) putBytes(graph, kGraphNode, node.encoded);
  putBytes(graph, kGraphName, "graph");
  for (const std::string& init : initializers) graph += init;
  putBytes(graph, kGraphInput, valueInfo(input, &input_shape));
  for (const std::string& out : outputs) putBytes(graph, kGraphOutput, valueInfo(out, nullptr));
  std::string model;
  putInt(model, kModelIrVersion, 7);
  std::string opset_id;
  putInt(opset_id, kOpsetVersion, opset);
  putBytes(model, kModelOpsetImport, opset_id);
  putBytes(model, kModelGraph, graph);
  return model;
}

}  // namespace ffi::vision
