#pragma once
// Writes a minimal valid ONNX model (one Identity node) with a chosen input shape: a model that loads
// in OpenCV DNN but is not XFeat. Hand-encoded protobuf, so tests need no ONNX tooling.

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace ffi::test {

namespace onnx_detail {
inline std::string varint(std::uint64_t v) {
  std::string out;
  do {
    std::uint8_t byte = v & 0x7f;
    v >>= 7;
    if (v) byte |= 0x80;
    out += static_cast<char>(byte);
  } while (v);
  return out;
}
inline std::string number(int field, std::uint64_t v) { return varint(static_cast<std::uint64_t>(field) << 3) + varint(v); }
inline std::string bytes(int field, const std::string& b) { return varint((static_cast<std::uint64_t>(field) << 3) | 2) + varint(b.size()) + b; }
inline std::string valueInfo(const std::string& name, const std::vector<int>& shape) {
  std::string dims;
  for (int d : shape) dims += bytes(1, number(1, static_cast<std::uint64_t>(d)));
  const std::string tensor = number(1, 1 /* FLOAT */) + bytes(2, dims);
  return bytes(1, name) + bytes(2, bytes(1, tensor));
}
}  // namespace onnx_detail

inline void writeIdentityOnnx(const std::string& path, const std::vector<int>& shape) {
  using namespace onnx_detail;
  const std::string node = bytes(1, "input") + bytes(2, "output") + bytes(3, "id") + bytes(4, "Identity");
  const std::string graph = bytes(1, node) + bytes(2, "not_xfeat") + bytes(11, valueInfo("input", shape)) +
                            bytes(12, valueInfo("output", shape));
  const std::string model = number(1, 7) + bytes(7, graph) + bytes(8, number(2, 11));
  std::ofstream(path, std::ios::binary) << model;
}

}  // namespace ffi::test
