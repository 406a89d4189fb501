#pragma once
// Typed records of the keyframe-graph map (DESIGN.md section 5).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ffi/mapformat/session_records.hpp"
#include "ffi/messages/pose.hpp"

namespace ffi::mapformat {

// How a descriptor row is stored. Float32/Float16 rows are float vectors (XFeat: 64 values); Int8 rows
// are their directions, one signed byte per value, the row scaled to a largest |value| of 127 (map
// schema 2 on; read back as unit vectors);
// Binary rows are bit strings compared by Hamming distance (ORB: 32 bytes).
enum class DescriptorEncoding { Float32, Float16, Int8, Binary };

std::string_view toString(DescriptorEncoding encoding);
std::optional<DescriptorEncoding> descriptorEncodingFromString(std::string_view text);
// Bytes one descriptor row takes for `dim` elements (binary: dim is the byte count).
std::size_t descriptorRowBytes(DescriptorEncoding encoding, int dim);

struct Keypoint {
  float x = 0.f, y = 0.f;  // pixels in the keyframe's image, origin at the top-left pixel's corner
};

// The features of one image. descriptors holds keypoints.size() rows of descriptorRowBytes() bytes each,
// row-major, little-endian.
struct FeatureSet {
  std::vector<Keypoint> keypoints;
  std::vector<float> scores;  // detector score per keypoint (same length as keypoints)
  DescriptorEncoding encoding = DescriptorEncoding::Float32;
  int descriptor_dim = 0;
  std::vector<std::uint8_t> descriptors;
};

using msg::Pose2D;  // m, m, rad

struct Segment {
  std::int64_t id = 0;
  std::string name;            // unique in the map
  std::string source_session;  // session_id of the session it was built from ("" when unknown)
  std::string created_utc;
};

// What is known about a keyframe without reading its blobs: cheap to hold for a whole map.
struct KeyframeHeader {
  std::int64_t id = 0;
  std::int64_t segment_id = 0;
  int seq = 0;                  // position in its segment, 0-based, increasing (gaps allowed after edits)
  Nanoseconds stamp_ns = 0;     // capture time in the source session
  int image_width = 0, image_height = 0;
  int feature_count = 0;
  Pose2D odom;                  // odometry pose at capture
  std::optional<Pose2D> ground_truth;  // evaluation only
};

struct Keyframe {
  KeyframeHeader header;
  FeatureSet features;
  std::string image_encoding;        // "png", "jpeg" or "" when no image is stored
  std::vector<std::uint8_t> image;   // encoded image bytes, may be empty
};

enum class EdgeKind { Temporal, Junction };
std::string_view toString(EdgeKind kind);

// Which statistic of the inliers' horizontal displacements an edge's builder took as "the" flow
// (vision.estimator.statistic); stored per edge (map schema 2 on).
enum class EdgeFlowStatistic { Mean, Median, Mode };
std::string_view toString(EdgeFlowStatistic statistic);
std::optional<EdgeFlowStatistic> edgeFlowStatisticFromString(std::string_view text);

// A directed edge K_from -> K_to. flow_* are statistics of the feature flow f(K_to | K_from) in pixels
// over the inliers' (u_from.x - u_to.x); see docs/map-format.md for the sign.
struct Edge {
  std::int64_t id = 0;
  EdgeKind kind = EdgeKind::Temporal;
  std::int64_t from_keyframe = 0;
  std::int64_t to_keyframe = 0;
  std::optional<double> flow_mean;  // px, mean; unknown in edges migrated from schema 1 (which stored the statistic here)
  double flow_median = 0.0;         // px
  double flow_mode = 0.0;           // px, histogram mode
  int matches = 0;                  // mutual matches before geometric verification
  int inliers = 0;                  // after RANSAC
  double scale_ratio = 1.0;         // spread of the K_to points over spread of the K_from points
  EdgeFlowStatistic flow_statistic = EdgeFlowStatistic::Mode;  // the statistic flow() returns

  // The edge's flow: the value of flow_statistic (px).
  double flow() const;
};

// One part of a route: a segment, optionally restricted to a seq range (inclusive).
struct RouteSpan {
  std::int64_t segment_id = 0;
  std::optional<int> first_seq;
  std::optional<int> last_seq;
};

struct Route {
  std::int64_t id = 0;
  std::string name;
  std::vector<RouteSpan> spans;  // in driving order
};

struct EditRecord {
  std::int64_t id = 0;
  std::string utc;               // ISO 8601
  std::string command;           // "build", "prune", "split", "merge", "trim", "rename", "stitch", ...
  std::string parameters_json;   // JSON object with the command's parameters
  std::string software_version;
};

// Feature backend that produced the map's features.
struct FeatureBackendInfo {
  std::string name;          // "xfeat" or "orb"
  std::string model_sha256;  // hex, empty for ORB
  int input_width = 0, input_height = 0;  // network input size (pixels), 0 for ORB
  int keypoint_budget = 0;
};

struct MapInfo {
  int schema_version = 0;        // filled in by the reader
  std::string software_version;  // filled in on create
  std::string map_id;            // random hex, unique per map file
  std::string created_utc;
  FeatureBackendInfo features;
  std::optional<CameraIntrinsics> camera;
  std::string build_parameters_yaml;
  std::vector<std::string> source_sessions;  // session ids
};

}  // namespace ffi::mapformat
