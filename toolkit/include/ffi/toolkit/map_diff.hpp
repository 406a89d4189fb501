#pragma once
// ffi-map diff: what differs between two maps. Keyframes are identified by (segment name, capture time),
// which stays the same when a map is rebuilt from the same sessions; edges by the keyframes they join.

#include <string>
#include <vector>

#include "ffi/mapformat/map_store.hpp"

namespace ffi::toolkit {

struct DiffTolerance {
  double flow_px = 0.5;        // edge flows differing by more are "changed"
  int inliers = 10;            // edge inlier counts differing by more are "changed"
  double pose_m = 1e-6;        // keyframe odometry poses differing by more are "changed"
  bool compare_meta = true;    // feature backend, model, camera, build parameters, sources
};

struct MapDifference {
  std::string what;    // "segment", "keyframe", "edge", "route", "meta"
  std::string change;  // "added", "removed", "changed"
  std::string key;     // which one
  std::string detail;  // how it differs
};

struct MapDiff {
  std::vector<MapDifference> differences;
  bool same() const { return differences.empty(); }
};

MapDiff diffMaps(const mapformat::MapStore& a, const mapformat::MapStore& b, const DiffTolerance& tolerance = {});

}  // namespace ffi::toolkit
