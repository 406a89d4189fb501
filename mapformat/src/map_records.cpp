#include "ffi/mapformat/map_records.hpp"

namespace ffi::mapformat {

std::string_view toString(DescriptorEncoding encoding) {
  switch (encoding) {
    case DescriptorEncoding::Float32: return "f32";
    case DescriptorEncoding::Float16: return "f16";
    case DescriptorEncoding::Int8: return "i8";
    case DescriptorEncoding::Binary: return "binary";
  }
  return "f32";
}

std::optional<DescriptorEncoding> descriptorEncodingFromString(std::string_view text) {
  if (text == "f32") return DescriptorEncoding::Float32;
  if (text == "f16") return DescriptorEncoding::Float16;
  if (text == "i8") return DescriptorEncoding::Int8;
  if (text == "binary") return DescriptorEncoding::Binary;
  return std::nullopt;
}

std::size_t descriptorRowBytes(DescriptorEncoding encoding, int dim) {
  const auto n = static_cast<std::size_t>(dim < 0 ? 0 : dim);
  switch (encoding) {
    case DescriptorEncoding::Float32: return n * 4;
    case DescriptorEncoding::Float16: return n * 2;
    case DescriptorEncoding::Int8: return n;
    case DescriptorEncoding::Binary: return n;
  }
  return n;
}

std::string_view toString(EdgeFlowStatistic statistic) {
  switch (statistic) {
    case EdgeFlowStatistic::Mean: return "mean";
    case EdgeFlowStatistic::Median: return "median";
    case EdgeFlowStatistic::Mode: return "mode";
  }
  return "mode";
}

std::optional<EdgeFlowStatistic> edgeFlowStatisticFromString(std::string_view text) {
  if (text == "mean") return EdgeFlowStatistic::Mean;
  if (text == "median") return EdgeFlowStatistic::Median;
  if (text == "mode") return EdgeFlowStatistic::Mode;
  return std::nullopt;
}

double Edge::flow() const {
  switch (flow_statistic) {
    case EdgeFlowStatistic::Mean: return flow_mean.value_or(flow_median);
    case EdgeFlowStatistic::Median: return flow_median;
    case EdgeFlowStatistic::Mode: return flow_mode;
  }
  return flow_mode;
}

std::string_view toString(EdgeKind kind) { return kind == EdgeKind::Temporal ? "temporal" : "junction"; }

}  // namespace ffi::mapformat
