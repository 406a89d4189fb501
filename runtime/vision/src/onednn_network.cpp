#include "ffi/vision/onednn_network.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <set>

#include "ffi/vision/onnx_graph.hpp"
#include "ffi/vision/vision_error.hpp"

#ifdef FFI_HAVE_ONEDNN
#include <omp.h>

#include <dnnl.hpp>
#endif

namespace ffi::vision {

#ifndef FFI_HAVE_ONEDNN

bool OneDnnNetwork::available() { return false; }

struct OneDnnNetwork::Impl {};

OneDnnNetwork::OneDnnNetwork(std::string_view, const std::string&, const std::vector<int>&, int) {
  throw VisionError("this build has no oneDNN (install libdnnl-dev and configure again); the OpenCV engine runs instead");
}
std::vector<cv::Mat> OneDnnNetwork::forward(const cv::Mat&, const std::vector<std::string>&) { return {}; }
std::string OneDnnNetwork::summary() const { return "oneDNN not built"; }

#else

bool OneDnnNetwork::available() { return true; }

namespace {

// A tensor of the running network: N C H W, stored channels-last (index ((n H + h) W + w) C + c).
struct Buffer {
  int n = 1, c = 1, h = 1, w = 1;
  std::vector<float> data;
  std::size_t size() const { return static_cast<std::size_t>(n) * c * h * w; }
};

[[noreturn]] void unsupported(const OnnxNode& node, const std::string& what) {
  throw VisionError("oneDNN engine: node '" + node.name + "' (" + node.op_type + "): " + what);
}

const OnnxAttribute* findAttribute(const std::vector<OnnxAttribute>& attributes, const std::string& name) {
  for (const OnnxAttribute& a : attributes) {
    if (a.name == name) return &a;
  }
  return nullptr;
}
std::int64_t intAttribute(const std::vector<OnnxAttribute>& a, const std::string& name, std::int64_t fallback) {
  const OnnxAttribute* p = findAttribute(a, name);
  return p ? p->i : fallback;
}
std::vector<std::int64_t> intsAttribute(const std::vector<OnnxAttribute>& a, const std::string& name, std::vector<std::int64_t> fallback) {
  const OnnxAttribute* p = findAttribute(a, name);
  return p ? p->ints : fallback;
}
std::string stringAttribute(const std::vector<OnnxAttribute>& a, const std::string& name, std::string fallback) {
  const OnnxAttribute* p = findAttribute(a, name);
  return p ? p->s : fallback;
}

// Source coordinate of output index `out` for ONNX Resize's coordinate transformation modes;
// `scale` is output over input: the given scale when the node has scales, else out_size / in_size.
float resizeSource(int out, int in_size, int out_size, float scale, const std::string& mode) {
  if (mode == "align_corners") return out_size == 1 ? 0.f : static_cast<float>(out) * (in_size - 1) / static_cast<float>(out_size - 1);
  if (mode == "asymmetric") return static_cast<float>(out) / scale;
  if (mode == "pytorch_half_pixel" && out_size == 1) return 0.f;
  return (static_cast<float>(out) + 0.5f) / scale - 0.5f;  // half_pixel, pytorch_half_pixel
}

// Attributes that change an operator's meaning in later opsets, refused when present with any value
// other than their default (they are not implemented).
void refuseAttributes(const OnnxNode& node, const std::vector<OnnxAttribute>& a, const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    if (findAttribute(a, name)) unsupported(node, "attribute '" + name + "' is not implemented");
  }
}

}  // namespace

// Bounds a hostile graph cannot pass: tensors, the convolutions' work, folded constants; layer
// geometry at most 1024 (kernel, stride, padding, dilation) and outputs at most 16384 per side.
constexpr std::size_t kMaxElements = std::size_t{1} << 26;  // 256 MiB; XFeat at 640x480 needs about 6 million
constexpr double kMaxMultiplyAdds = 68.7e9;                 // 2^36 per forward pass; XFeat about 0.7e9
constexpr std::size_t kMaxFoldedValues = 4096;              // shape arithmetic only
constexpr std::int64_t kMaxGeometry = 1024, kMaxSide = 16384;

bool geometryInRange(const std::vector<std::int64_t>& values, std::int64_t low) {
  return std::all_of(values.begin(), values.end(), [low](std::int64_t v) { return v >= low && v <= kMaxGeometry; });
}

struct OneDnnNetwork::Impl {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream{engine};
  int threads = 1;
  std::string input_name;
  std::deque<Buffer> buffers;               // stable addresses: primitives' memories point into them
  std::map<std::string, Buffer*> tensors;   // running tensors by name
  std::map<std::string, OnnxTensor> constants;
  std::vector<std::function<void()>> steps;
  std::map<std::string, int> ran;           // operator -> nodes, for summary()
  int fused_relu = 0;

  std::size_t elements = 0;        // of every buffer, bounded: a hostile graph must not exhaust memory
  double multiply_adds = 0.0;       // of every convolution, bounded: nor take hours
  Buffer& newBuffer(const std::string& name, int n, int c, int h, int w) {
    const std::size_t size = static_cast<std::size_t>(n) * c * h * w;
    if (size > kMaxElements || elements + size > kMaxElements) {
      throw VisionError("oneDNN engine: tensor '" + name + "' would bring the network's tensors above " + std::to_string(kMaxElements) + " floats");
    }
    elements += size;
    Buffer& b = buffers.emplace_back();
    b.n = n, b.c = c, b.h = h, b.w = w;
    b.data.assign(b.size(), 0.f);
    tensors[name] = &b;
    return b;
  }
  Buffer& tensor(const OnnxNode& node, std::size_t input) {
    if (input >= node.inputs.size()) unsupported(node, "input " + std::to_string(input) + " is missing");
    const auto it = tensors.find(node.inputs[input]);
    if (it == tensors.end()) unsupported(node, "input '" + node.inputs[input] + "' is not a computed tensor (a constant where a tensor was expected, or unknown)");
    return *it->second;
  }
  const OnnxTensor* constant(const OnnxNode& node, std::size_t input) const {
    if (input >= node.inputs.size() || node.inputs[input].empty()) return nullptr;
    const auto it = constants.find(node.inputs[input]);
    return it == constants.end() ? nullptr : &it->second;
  }
  dnnl::memory::desc nhwc(const Buffer& b) const {
    return dnnl::memory::desc({b.n, b.c, b.h, b.w}, dnnl::memory::data_type::f32, dnnl::memory::format_tag::nhwc);
  }

  void addConv(const OnnxNode& node, const std::vector<OnnxAttribute>& a, const std::string& output, bool relu);
  void addFolded(const OnnxNode& node, const std::vector<OnnxAttribute>& a, const std::vector<int>* input_shape);
  void addAveragePool(const OnnxNode& node, const std::vector<OnnxAttribute>& a);
  void addResize(const OnnxNode& node, const std::vector<OnnxAttribute>& a);
  void addInstanceNorm(const OnnxNode& node, const std::vector<OnnxAttribute>& a);
};

void OneDnnNetwork::Impl::addConv(const OnnxNode& node, const std::vector<OnnxAttribute>& a, const std::string& output, bool relu) {
  Buffer& x = tensor(node, 0);
  const OnnxTensor* weights = constant(node, 1);
  if (!weights || weights->data_type != OnnxTensor::kFloat || weights->dims.size() != 4) unsupported(node, "weights must be a float initialiser of 4 dimensions");
  if (intAttribute(a, "group", 1) != 1) unsupported(node, "groups other than 1");
  if (const std::string pad = stringAttribute(a, "auto_pad", "NOTSET"); pad != "NOTSET") unsupported(node, "auto_pad " + pad);
  const int oc = static_cast<int>(weights->dims[0]), ic = static_cast<int>(weights->dims[1]);
  const int kh = static_cast<int>(weights->dims[2]), kw = static_cast<int>(weights->dims[3]);
  if (ic != x.c) unsupported(node, "weights for " + std::to_string(ic) + " input channels, the input has " + std::to_string(x.c));
  const auto strides = intsAttribute(a, "strides", {1, 1}), dilations = intsAttribute(a, "dilations", {1, 1});
  const auto pads = intsAttribute(a, "pads", {0, 0, 0, 0});
  if (strides.size() != 2 || dilations.size() != 2 || pads.size() != 4) unsupported(node, "only 2-D convolutions");
  if (const auto ks = intsAttribute(a, "kernel_shape", {kh, kw}); ks != std::vector<std::int64_t>{kh, kw}) unsupported(node, "kernel_shape differs from the weights");
  if (!geometryInRange(strides, 1) || !geometryInRange(dilations, 1) || !geometryInRange(pads, 0) || !geometryInRange({kh, kw}, 1)) {
    unsupported(node, "kernel, stride and dilation must be in [1, 1024], padding in [0, 1024]");
  }
  const auto extent = [](int in, std::int64_t k, std::int64_t s, std::int64_t d, std::int64_t p0, std::int64_t p1) {
    const std::int64_t span = in + p0 + p1 - ((k - 1) * d + 1);
    return span < 0 ? std::int64_t{0} : span / s + 1;
  };
  const std::int64_t oh64 = extent(x.h, kh, strides[0], dilations[0], pads[0], pads[2]);
  const std::int64_t ow64 = extent(x.w, kw, strides[1], dilations[1], pads[1], pads[3]);
  if (oh64 < 1 || ow64 < 1 || oh64 > kMaxSide || ow64 > kMaxSide) unsupported(node, "an output of " + std::to_string(oh64) + " x " + std::to_string(ow64));
  const int oh = static_cast<int>(oh64), ow = static_cast<int>(ow64);
  multiply_adds += static_cast<double>(oh) * ow * oc * ic * kh * kw;
  if (multiply_adds > kMaxMultiplyAdds) unsupported(node, "the network's convolutions would exceed 2^36 multiply-adds per pass");
  std::vector<float> bias(static_cast<std::size_t>(oc), 0.f);
  if (const OnnxTensor* b = constant(node, 2)) {
    if (b->data_type != OnnxTensor::kFloat || b->floats.size() != static_cast<std::size_t>(oc)) unsupported(node, "bias must hold one float per output channel");
    bias = b->floats;
  } else if (node.inputs.size() > 2 && !node.inputs[2].empty()) {
    unsupported(node, "bias '" + node.inputs[2] + "' is not an initialiser");
  }
  Buffer& y = newBuffer(output, x.n, oc, oh, ow);
  using dt = dnnl::memory::data_type;
  using tag = dnnl::memory::format_tag;
  const dnnl::memory::desc weights_any({oc, ic, kh, kw}, dt::f32, tag::any);
  const dnnl::memory::desc bias_desc({oc}, dt::f32, tag::x);
  const dnnl::convolution_forward::desc desc(dnnl::prop_kind::forward_inference, dnnl::algorithm::convolution_direct, nhwc(x), weights_any, bias_desc,
                                             nhwc(y), {strides[0], strides[1]}, {dilations[0] - 1, dilations[1] - 1}, {pads[0], pads[1]},
                                             {pads[2], pads[3]});
  dnnl::primitive_attr attr;
  if (relu) {
    dnnl::post_ops ops;
    ops.append_eltwise(1.f, dnnl::algorithm::eltwise_relu, 0.f, 0.f);
    attr.set_post_ops(ops);
  }
  const dnnl::convolution_forward::primitive_desc pd(desc, attr, engine);
  // The weights once into the layout the kernel wants (a blocked one), at build time.
  dnnl::memory user_weights({{oc, ic, kh, kw}, dt::f32, tag::oihw}, engine, const_cast<float*>(weights->floats.data()));
  dnnl::memory kernel_weights(pd.weights_desc(), engine);
  dnnl::reorder(user_weights, kernel_weights).execute(stream, user_weights, kernel_weights);
  dnnl::memory bias_memory(bias_desc, engine);
  std::copy(bias.begin(), bias.end(), static_cast<float*>(bias_memory.get_data_handle()));
  stream.wait();
  dnnl::memory src(nhwc(x), engine, x.data.data()), dst(nhwc(y), engine, y.data.data());
  steps.push_back([this, conv = dnnl::convolution_forward(pd), src, kernel_weights, bias_memory, dst]() {
    conv.execute(stream, {{DNNL_ARG_SRC, src}, {DNNL_ARG_WEIGHTS, kernel_weights}, {DNNL_ARG_BIAS, bias_memory}, {DNNL_ARG_DST, dst}});
  });
  ++ran["Conv"];
  if (relu) ++fused_relu;
}

// Shape arithmetic on constants (XFeat computes Resize's output size from Shape, Slice and Concat).
void OneDnnNetwork::Impl::addFolded(const OnnxNode& node, const std::vector<OnnxAttribute>& a, const std::vector<int>*) {
  if (node.outputs.size() != 1) unsupported(node, "more than one output");
  OnnxTensor out;
  out.name = node.outputs[0];
  if (node.op_type == "Constant") {
    const OnnxAttribute* value = findAttribute(a, "value");
    if (!value || value->t.size() != 1) unsupported(node, "only a 'value' tensor");
    out = value->t[0];
    out.name = node.outputs[0];
  } else if (node.op_type == "Shape") {
    refuseAttributes(node, a, {"start", "end"});
    const Buffer& x = tensor(node, 0);
    out.data_type = OnnxTensor::kInt64;
    out.dims = {4};
    out.ints = {x.n, x.c, x.h, x.w};
  } else if (node.op_type == "Identity") {
    const OnnxTensor* x = constant(node, 0);
    if (!x) unsupported(node, "Identity of a computed tensor");
    if (x->floats.size() + x->ints.size() > kMaxFoldedValues) unsupported(node, "more than 4096 values (shape arithmetic only)");
    out = *x;
    out.name = node.outputs[0];
  } else if (node.op_type == "Slice" || node.op_type == "Concat") {
    std::vector<const OnnxTensor*> in;
    for (std::size_t k = 0; k < node.inputs.size(); ++k) {
      const OnnxTensor* t = constant(node, k);
      if (!t && !(node.op_type == "Slice" && node.inputs[k].empty())) unsupported(node, "input '" + node.inputs[k] + "' is not constant");
      in.push_back(t);
    }
    if (in.empty() || !in[0] || in[0]->dims.size() != 1 || in[0]->data_type == OnnxTensor::kFloat) unsupported(node, "only 1-D integer tensors");
    if (in[0]->ints.size() > kMaxFoldedValues) unsupported(node, "more than 4096 values (shape arithmetic only)");
    if (node.op_type == "Concat" && intAttribute(a, "axis", 0) != 0 && intAttribute(a, "axis", 0) != -1) unsupported(node, "an axis other than 0 of 1-D tensors");
    out.data_type = OnnxTensor::kInt64;
    if (node.op_type == "Concat") {
      for (const OnnxTensor* t : in) {
        if (t->dims.size() != 1 || t->data_type == OnnxTensor::kFloat) unsupported(node, "only 1-D integer tensors");
        out.ints.insert(out.ints.end(), t->ints.begin(), t->ints.end());
        if (out.ints.size() > kMaxFoldedValues) unsupported(node, "more than 4096 values (shape arithmetic only)");
      }
    } else {
      if (in.size() < 3 || !in[1] || !in[2] || in[1]->ints.size() != 1 || in[2]->ints.size() != 1) unsupported(node, "one start and one end");
      if (in.size() > 3 && in[3] && (in[3]->ints.size() != 1 || in[3]->ints[0] != 0)) unsupported(node, "axes other than 0");
      if (in.size() > 4 && in[4] && (in[4]->ints.size() != 1 || in[4]->ints[0] != 1)) unsupported(node, "steps other than 1");
      const auto n = static_cast<std::int64_t>(in[0]->ints.size());
      const auto clampIndex = [n](std::int64_t i) { return std::clamp(i < 0 ? i + n : i, std::int64_t{0}, n); };
      const std::int64_t begin = clampIndex(in[1]->ints[0]), end = clampIndex(in[2]->ints[0]);
      for (std::int64_t i = begin; i < end; ++i) out.ints.push_back(in[0]->ints[static_cast<std::size_t>(i)]);
    }
    out.dims = {static_cast<std::int64_t>(out.ints.size())};
  } else {
    unsupported(node, "not implemented");
  }
  constants[node.outputs[0]] = std::move(out);
}

void OneDnnNetwork::Impl::addAveragePool(const OnnxNode& node, const std::vector<OnnxAttribute>& a) {
  Buffer& x = tensor(node, 0);
  const auto kernel = intsAttribute(a, "kernel_shape", {});
  const auto strides = intsAttribute(a, "strides", {1, 1});
  const auto pads = intsAttribute(a, "pads", {0, 0, 0, 0});
  if (kernel.size() != 2 || strides.size() != 2 || pads.size() != 4) unsupported(node, "only 2-D pooling");
  if (intAttribute(a, "ceil_mode", 0) != 0) unsupported(node, "ceil_mode 1");
  if (stringAttribute(a, "auto_pad", "NOTSET") != "NOTSET") unsupported(node, "auto_pad");
  refuseAttributes(node, a, {"dilations"});
  if (!geometryInRange(kernel, 1) || !geometryInRange(strides, 1) || !geometryInRange(pads, 0)) {
    unsupported(node, "kernel and stride must be in [1, 1024], padding in [0, 1024]");
  }
  if (pads[0] >= kernel[0] || pads[2] >= kernel[0] || pads[1] >= kernel[1] || pads[3] >= kernel[1]) unsupported(node, "padding as large as the kernel");
  const bool include_pad = intAttribute(a, "count_include_pad", 0) != 0;
  const std::int64_t span_h = x.h + pads[0] + pads[2] - kernel[0], span_w = x.w + pads[1] + pads[3] - kernel[1];
  if (span_h < 0 || span_w < 0) unsupported(node, "a kernel larger than the padded input");
  const int oh = static_cast<int>(span_h / strides[0] + 1), ow = static_cast<int>(span_w / strides[1] + 1);
  Buffer& y = newBuffer(node.outputs[0], x.n, x.c, oh, ow);
  const dnnl::pooling_forward::desc desc(dnnl::prop_kind::forward_inference,
                                         include_pad ? dnnl::algorithm::pooling_avg_include_padding : dnnl::algorithm::pooling_avg_exclude_padding,
                                         nhwc(x), nhwc(y), {strides[0], strides[1]}, {kernel[0], kernel[1]}, {pads[0], pads[1]}, {pads[2], pads[3]});
  const dnnl::pooling_forward::primitive_desc pd(desc, engine);
  dnnl::memory src(nhwc(x), engine, x.data.data()), dst(nhwc(y), engine, y.data.data());
  steps.push_back([this, pool = dnnl::pooling_forward(pd), src, dst]() { pool.execute(stream, {{DNNL_ARG_SRC, src}, {DNNL_ARG_DST, dst}}); });
  ++ran["AveragePool"];
}

void OneDnnNetwork::Impl::addResize(const OnnxNode& node, const std::vector<OnnxAttribute>& a) {
  Buffer& x = tensor(node, 0);
  if (const std::string mode = stringAttribute(a, "mode", "nearest"); mode != "linear") unsupported(node, "mode '" + mode + "' (only linear)");
  refuseAttributes(node, a, {"antialias", "axes", "keep_aspect_ratio_policy"});
  const std::string transform = stringAttribute(a, "coordinate_transformation_mode", "half_pixel");
  if (transform != "half_pixel" && transform != "pytorch_half_pixel" && transform != "align_corners" && transform != "asymmetric") {
    unsupported(node, "coordinate_transformation_mode '" + transform + "'");
  }
  int oh = 0, ow = 0;
  std::optional<float> scale_h, scale_w;  // given scales (else output over input)
  const OnnxTensor* sizes = constant(node, 3);
  const OnnxTensor* scales = constant(node, 2);
  if (sizes && sizes->ints.size() == 4) {
    if (sizes->ints[0] != x.n || sizes->ints[1] != x.c) unsupported(node, "resizing other than height and width");
    if (sizes->ints[2] < 1 || sizes->ints[3] < 1 || sizes->ints[2] > kMaxSide || sizes->ints[3] > kMaxSide) unsupported(node, "sizes outside [1, 16384]");
    oh = static_cast<int>(sizes->ints[2]);
    ow = static_cast<int>(sizes->ints[3]);
  } else if (scales && scales->floats.size() == 4) {
    if (scales->floats[0] != 1.f || scales->floats[1] != 1.f) unsupported(node, "resizing other than height and width");
    const double h = std::floor(x.h * static_cast<double>(scales->floats[2])), w = std::floor(x.w * static_cast<double>(scales->floats[3]));
    if (!(h >= 1 && w >= 1 && h <= kMaxSide && w <= kMaxSide)) unsupported(node, "scales giving an output outside [1, 16384]");  // also NaN
    oh = static_cast<int>(h);
    ow = static_cast<int>(w);
    scale_h = scales->floats[2];
    scale_w = scales->floats[3];
  } else {
    unsupported(node, "neither constant sizes nor constant scales of 4 values");
  }
  Buffer& y = newBuffer(node.outputs[0], x.n, x.c, oh, ow);
  // Per output row and column: the two source indices and the weight of the second (edges clamped).
  struct Tap {
    int i0, i1;
    float t;
  };
  const auto taps = [&](int in, int out, std::optional<float> given) {
    const float scale = given.value_or(static_cast<float>(out) / static_cast<float>(in));
    std::vector<Tap> v(static_cast<std::size_t>(out));
    for (int o = 0; o < out; ++o) {
      const float s = std::clamp(resizeSource(o, in, out, scale, transform), 0.f, static_cast<float>(in - 1));
      const int i0 = std::min(static_cast<int>(std::floor(s)), in - 1);
      v[static_cast<std::size_t>(o)] = {i0, std::min(i0 + 1, in - 1), s - static_cast<float>(i0)};
    }
    return v;
  };
  steps.push_back([&x, &y, rows = taps(x.h, oh, scale_h), cols = taps(x.w, ow, scale_w)]() {
    const std::size_t c = static_cast<std::size_t>(x.c);
    for (int n = 0; n < x.n; ++n) {
      for (int oy = 0; oy < y.h; ++oy) {
        const Tap r = rows[static_cast<std::size_t>(oy)];
        const float* top = &x.data[(static_cast<std::size_t>(n) * x.h + r.i0) * x.w * c];
        const float* bottom = &x.data[(static_cast<std::size_t>(n) * x.h + r.i1) * x.w * c];
        for (int ox = 0; ox < y.w; ++ox) {
          const Tap k = cols[static_cast<std::size_t>(ox)];
          float* q = &y.data[((static_cast<std::size_t>(n) * y.h + oy) * y.w + ox) * c];
          const float* a0 = top + static_cast<std::size_t>(k.i0) * c;
          const float* a1 = top + static_cast<std::size_t>(k.i1) * c;
          const float* b0 = bottom + static_cast<std::size_t>(k.i0) * c;
          const float* b1 = bottom + static_cast<std::size_t>(k.i1) * c;
          for (std::size_t ch = 0; ch < c; ++ch) {
            const float upper = a0[ch] + k.t * (a1[ch] - a0[ch]);
            const float lower = b0[ch] + k.t * (b1[ch] - b0[ch]);
            q[ch] = upper + r.t * (lower - upper);
          }
        }
      }
    }
  });
  ++ran["Resize"];
}

void OneDnnNetwork::Impl::addInstanceNorm(const OnnxNode& node, const std::vector<OnnxAttribute>& a) {
  Buffer& x = tensor(node, 0);
  const OnnxTensor* scale = constant(node, 1);
  const OnnxTensor* bias = constant(node, 2);
  const auto channels = static_cast<std::size_t>(x.c);
  if (!scale || !bias || scale->floats.size() != channels || bias->floats.size() != channels) unsupported(node, "scale and bias must be constants of one float per channel");
  const OnnxAttribute* eps_attribute = findAttribute(a, "epsilon");
  const float epsilon = eps_attribute ? eps_attribute->f : 1e-5f;
  Buffer& y = newBuffer(node.outputs[0], x.n, x.c, x.h, x.w);
  steps.push_back([&x, &y, gamma = scale->floats, beta = bias->floats, epsilon]() {
    const std::size_t c = static_cast<std::size_t>(x.c), plane = static_cast<std::size_t>(x.h) * x.w;
    for (int n = 0; n < x.n; ++n) {
      const float* p = &x.data[static_cast<std::size_t>(n) * plane * c];
      float* q = &y.data[static_cast<std::size_t>(n) * plane * c];
      // Per channel: the mean and the (biased) variance over the plane, as ONNX defines them.
      const cv::Mat in(static_cast<int>(plane), static_cast<int>(c), CV_32F, const_cast<float*>(p));
      std::vector<float> mul(c), add(c);
      for (std::size_t ch = 0; ch < c; ++ch) {
        cv::Scalar mean, deviation;
        cv::meanStdDev(c == 1 ? in : cv::Mat(in.col(static_cast<int>(ch)).clone()), mean, deviation);
        mul[ch] = static_cast<float>(gamma[ch] / std::sqrt(deviation[0] * deviation[0] + epsilon));
        add[ch] = static_cast<float>(beta[ch] - mean[0] * mul[ch]);
      }
      if (c == 1) {
        cv::Mat out(static_cast<int>(plane), 1, CV_32F, q);
        in.convertTo(out, CV_32F, mul[0], add[0]);  // vectorised
        continue;
      }
      for (std::size_t i = 0; i < plane; ++i) {
        for (std::size_t ch = 0; ch < c; ++ch) q[i * c + ch] = p[i * c + ch] * mul[ch] + add[ch];
      }
    }
  });
  ++ran["InstanceNormalization"];
}

OneDnnNetwork::OneDnnNetwork(std::string_view onnx_bytes, const std::string& input, const std::vector<int>& input_shape, int threads)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (threads < 1) throw VisionError("oneDNN engine: threads must be >= 1, got " + std::to_string(threads));
  if (input_shape.size() != 4 || input_shape[0] != 1 || input_shape[1] < 1 || input_shape[2] < 1 || input_shape[3] < 1) {
    throw VisionError("oneDNN engine: the input shape must be 1 x C x H x W with C, H, W >= 1");
  }
  m.threads = threads;
  m.input_name = input;
  const OnnxModel model = parseOnnxModel(onnx_bytes);
  for (OnnxTensor& t : parseOnnxInitializers(model)) m.constants[t.name] = std::move(t);
  m.newBuffer(input, input_shape[0], input_shape[1], input_shape[2], input_shape[3]);

  // Readers of each tensor (a graph output counts as one), to fuse a Relu into the Conv before it.
  std::map<std::string, int> readers;
  for (const OnnxNode& node : model.nodes) {
    for (const std::string& in : node.inputs) ++readers[in];
  }
  for (const std::string& out : model.graph_outputs) ++readers[out];
  std::map<std::string, std::size_t> first_reader;  // the first node after a tensor's writer that reads it
  for (std::size_t j = 0; j < model.nodes.size(); ++j) {
    for (const std::string& in : model.nodes[j].inputs) first_reader.emplace(in, j);
  }
  std::set<std::size_t> fused;  // Relu nodes folded into their convolution
  omp_set_num_threads(threads);
  try {
    for (std::size_t k = 0; k < model.nodes.size(); ++k) {
      if (fused.count(k)) continue;
      const OnnxNode& node = model.nodes[k];
      const std::vector<OnnxAttribute> a = parseOnnxAttributes(node);
      const std::string& op = node.op_type;
      if (node.outputs.empty()) unsupported(node, "no output");
      if (op == "Conv") {
        std::string output = node.outputs[0];
        bool relu = false;
        if (const auto reader = first_reader.find(output); readers[output] == 1 && reader != first_reader.end() && reader->second > k) {
          const OnnxNode& next = model.nodes[reader->second];
          if (next.op_type == "Relu" && next.inputs.size() == 1 && next.outputs.size() == 1) {
            fused.insert(reader->second);
            output = next.outputs[0];
            relu = true;
          }
        }
        m.addConv(node, a, output, relu);
      } else if (op == "Relu" || op == "Sigmoid") {
        Buffer& x = m.tensor(node, 0);
        Buffer& y = m.newBuffer(node.outputs[0], x.n, x.c, x.h, x.w);
        if (op == "Relu") {
          m.steps.push_back([&x, &y]() { std::transform(x.data.begin(), x.data.end(), y.data.begin(), [](float v) { return v > 0.f ? v : 0.f; }); });
        } else {
          m.steps.push_back([&x, &y]() { std::transform(x.data.begin(), x.data.end(), y.data.begin(), [](float v) { return 1.f / (1.f + std::exp(-v)); }); });
        }
        ++m.ran[op];
      } else if (op == "Add") {
        Buffer& x = m.tensor(node, 0);
        Buffer& z = m.tensor(node, 1);
        if (x.n != z.n || x.c != z.c || x.h != z.h || x.w != z.w) unsupported(node, "inputs of different shapes (no broadcasting)");
        Buffer& y = m.newBuffer(node.outputs[0], x.n, x.c, x.h, x.w);
        m.steps.push_back([&x, &z, &y]() { std::transform(x.data.begin(), x.data.end(), z.data.begin(), y.data.begin(), std::plus<float>()); });
        ++m.ran[op];
      } else if (op == "ReduceMean") {
        Buffer& x = m.tensor(node, 0);
        if (intsAttribute(a, "axes", {}) != std::vector<std::int64_t>{1} || intAttribute(a, "keepdims", 1) != 1) unsupported(node, "only the mean over channels, keepdims 1");
        Buffer& y = m.newBuffer(node.outputs[0], x.n, 1, x.h, x.w);
        m.steps.push_back([&x, &y]() {
          const std::size_t c = static_cast<std::size_t>(x.c);
          for (std::size_t i = 0; i < y.size(); ++i) {
            float s = 0.f;
            for (std::size_t ch = 0; ch < c; ++ch) s += x.data[i * c + ch];
            y.data[i] = s / static_cast<float>(c);
          }
        });
        ++m.ran[op];
      } else if (op == "InstanceNormalization") {
        m.addInstanceNorm(node, a);
      } else if (op == "AveragePool") {
        m.addAveragePool(node, a);
      } else if (op == "Resize") {
        m.addResize(node, a);
      } else if (op == "Constant" || op == "Shape" || op == "Slice" || op == "Concat" || op == "Identity") {
        m.addFolded(node, a, nullptr);
      } else {
        unsupported(node, "not implemented by this runner");
      }
    }
  } catch (const dnnl::error& e) {
    throw VisionError(std::string("oneDNN engine: a primitive could not be built: ") + e.what());
  } catch (const std::bad_alloc&) {
    throw VisionError("oneDNN engine: out of memory while building the network");
  }
  for (const std::string& out : model.graph_outputs) {
    if (!m.tensors.count(out)) throw VisionError("oneDNN engine: the graph output '" + out + "' is not computed by any node");
  }
}

std::vector<cv::Mat> OneDnnNetwork::forward(const cv::Mat& input, const std::vector<std::string>& outputs) {
  Impl& m = *impl_;
  Buffer& in = *m.tensors.at(m.input_name);
  if (input.type() != CV_32F || input.dims != 4 || input.size[0] != in.n || input.size[1] != in.c || input.size[2] != in.h || input.size[3] != in.w) {
    throw VisionError("oneDNN engine: the input must be a CV_32F blob of " + std::to_string(in.n) + " x " + std::to_string(in.c) + " x " +
                      std::to_string(in.h) + " x " + std::to_string(in.w));
  }
  const cv::Mat blob = input.isContinuous() ? input : input.clone();
  const int plane = in.h * in.w;
  if (in.c == 1) {
    std::copy(blob.ptr<float>(), blob.ptr<float>() + plane, in.data.begin());
  } else {
    const cv::Mat chw(in.c, plane, CV_32F, const_cast<float*>(blob.ptr<float>()));
    cv::Mat hwc(plane, in.c, CV_32F, in.data.data());
    cv::transpose(chw, hwc);
  }
  omp_set_num_threads(m.threads);  // oneDNN's OpenMP regions take the calling thread's setting
  // Host loops read the primitives' outputs directly: with oneDNN's OpenMP runtime (Debian's build) a CPU
  // stream executes each primitive before execute() returns.
  for (const auto& step : m.steps) step();
  m.stream.wait();
  omp_pause_resource_all(omp_pause_soft);
  std::vector<cv::Mat> result;
  for (const std::string& name : outputs) {
    const auto it = m.tensors.find(name);
    if (it == m.tensors.end()) throw VisionError("oneDNN engine: no output named '" + name + "'");
    const Buffer& b = *it->second;
    const int shape[] = {b.n, b.c, b.h, b.w};
    cv::Mat out(4, shape, CV_32F);
    const int hw = b.h * b.w;
    for (int n = 0; n < b.n; ++n) {
      const cv::Mat hwc(hw, b.c, CV_32F, const_cast<float*>(b.data.data()) + static_cast<std::size_t>(n) * hw * b.c);
      cv::Mat chw(b.c, hw, CV_32F, out.ptr<float>() + static_cast<std::size_t>(n) * hw * b.c);
      if (b.c == 1) {
        hwc.reshape(1, 1).copyTo(chw);
      } else {
        cv::transpose(hwc, chw);
      }
    }
    result.push_back(out);
  }
  return result;
}

std::string OneDnnNetwork::summary() const {
  std::string s;
  for (const auto& [op, count] : impl_->ran) {
    if (!s.empty()) s += ", ";
    s += std::to_string(count) + " " + op;
    if (op == "Conv" && impl_->fused_relu > 0) s += " (" + std::to_string(impl_->fused_relu) + " with Relu)";
  }
  return s;
}

#endif

OneDnnNetwork::~OneDnnNetwork() = default;
OneDnnNetwork::OneDnnNetwork(OneDnnNetwork&&) noexcept = default;
OneDnnNetwork& OneDnnNetwork::operator=(OneDnnNetwork&&) noexcept = default;

}  // namespace ffi::vision
