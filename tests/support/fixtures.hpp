#pragma once
// Small, deterministic records for mapformat tests.

#include <cstdint>
#include <random>
#include <vector>

#include "ffi/mapformat/map_records.hpp"
#include "ffi/mapformat/session_records.hpp"

namespace ffi::test {

inline mapformat::SessionInfo sampleSessionInfo() {
  mapformat::SessionInfo info;
  info.robot = "test-robot";
  info.driver = "test";
  info.camera = msg::CameraIntrinsics{640, 480, 500.0, 500.0, 320.0, 240.0, {0.01, -0.02, 0.0, 0.0}};
  info.config_yaml = "teach:\n  rate_hz: 15\n";
  return info;
}

inline mapformat::CameraFrame sampleFrame(std::int64_t stamp_ns, std::size_t bytes = 64, unsigned seed = 1) {
  mapformat::CameraFrame f;
  f.stamp_ns = stamp_ns;
  f.width = 640;
  f.height = 480;
  f.encoding = "png";
  std::mt19937 rng(seed);
  f.data.resize(bytes);
  for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
  return f;
}

inline mapformat::FeatureSet sampleFeatures(int count, unsigned seed, int dim = 64,
                                            mapformat::DescriptorEncoding encoding = mapformat::DescriptorEncoding::Float16) {
  mapformat::FeatureSet f;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> x(0.f, 640.f), y(0.f, 480.f), s(0.f, 1.f);
  for (int i = 0; i < count; ++i) {
    f.keypoints.push_back({x(rng), y(rng)});
    f.scores.push_back(s(rng));
  }
  f.encoding = encoding;
  f.descriptor_dim = dim;
  f.descriptors.resize(static_cast<std::size_t>(count) * mapformat::descriptorRowBytes(encoding, dim));
  for (auto& b : f.descriptors) b = static_cast<std::uint8_t>(rng());
  return f;
}

inline mapformat::MapInfo sampleMapInfo() {
  mapformat::MapInfo info;
  info.features = {"xfeat", "004805831a50b73bd6c2605913508d65b938a690160e1ff7f3a2f7ede8e4428c", 640, 480, 1000};
  info.camera = msg::CameraIntrinsics{640, 480, 500.0, 500.0, 320.0, 240.0, {}};
  info.build_parameters_yaml = "keyframes:\n  min_displacement_px: 20\n";
  info.source_sessions = {"abc123"};
  return info;
}

}  // namespace ffi::test
