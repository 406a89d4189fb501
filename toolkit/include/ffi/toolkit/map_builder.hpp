#pragma once
// ffi-map build: sessions in, one map out. One segment per session; keyframes by KeyframeSelector;
// a temporal edge with its feature flow between consecutive keyframes; provenance in the meta table.
//
// The map is written to "<output>.partial" and renamed over <output> only when the build succeeded, so a
// failed or interrupted build never leaves a half-written map and never destroys an existing one.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "ffi/toolkit/map_build_config.hpp"

namespace ffi::toolkit {

struct SegmentBuildReport {
  std::string session_path;
  std::string segment_name;
  int frames = 0;            // frames in the session
  int unusable_frames = 0;   // undecodable or with fewer than min_features features
  int keyframes = 0;
  int gaps = 0;              // places where even consecutive frames did not overlap
  double length_m = 0.0;     // odometry path length between the first and last keyframe
  double mean_spacing_m = 0.0;
  double mean_abs_flow_px = 0.0, max_abs_flow_px = 0.0;  // over the segment's temporal edges
  double mean_inliers = 0.0;
  std::vector<std::string> warnings;
};

struct MapBuildReport {
  std::filesystem::path output;
  std::string backend;
  std::vector<SegmentBuildReport> segments;
  int keyframes() const;
};

struct BuildProgress {
  std::string session;
  int frame = 0, frames = 0, keyframes = 0;
};

class MapBuilder {
 public:
  using ProgressCallback = std::function<void(const BuildProgress&)>;
  MapBuilder(MapBuildConfig config, ProgressCallback progress = {});

  // Throws BuildError for a session without usable frames, and MapFormatError / VisionError for bad
  // inputs; the output path is left untouched then.
  MapBuildReport build(const std::vector<std::filesystem::path>& sessions, const std::filesystem::path& output,
                       bool overwrite) const;

 private:
  MapBuildConfig config_;
  ProgressCallback progress_;
};

class BuildError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ffi::toolkit
