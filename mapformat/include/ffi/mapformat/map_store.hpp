#pragma once
// The keyframe-graph map store (DESIGN.md section 5): one SQLite file with segments, keyframes, temporal
// and junction edges, routes, meta/provenance and the edit history.
//
// Opening reads only the meta table. Keyframe headers are small and read per segment; features and
// images are read on demand, one keyframe at a time, so a long map never sits in memory whole.
// stats() counts those reads so callers and tests can see what was pulled in.
//
// Threads: a MapStore is used by one thread at a time, const methods included (they read through one
// SQLite connection opened without its mutex, and count into stats()); a thread that needs the map
// concurrently opens its own MapStore. The repeat runtime loads on its control thread and hands the
// decoded features to its matching threads with shared ownership (repeat/keyframe_source.hpp).

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "ffi/mapformat/map_records.hpp"

namespace ffi::mapformat {

enum class MapAccess { ReadOnly, ReadWrite };

struct MapStoreStats {
  std::int64_t header_rows = 0;     // keyframe header rows decoded
  std::int64_t feature_loads = 0;   // loadFeatures() calls that read blobs
  std::int64_t feature_bytes = 0;   // blob bytes those calls read
  std::int64_t image_loads = 0;     // loadImage() calls that read a blob
};

struct EncodedImage {
  std::string encoding;  // "png" or "jpeg"
  std::vector<std::uint8_t> data;
};

class MapStore {
 public:
  // Creates a new, empty map. Refuses to replace an existing file unless `overwrite`.
  static MapStore create(const std::filesystem::path& path, MapInfo info, bool overwrite = false);
  // Opens an existing map; throws MapFormatError for anything that is not a readable ffi-vtr map.
  static MapStore open(const std::filesystem::path& path, MapAccess access = MapAccess::ReadOnly);

  ~MapStore();
  MapStore(MapStore&&) noexcept;
  MapStore& operator=(MapStore&&) noexcept;

  const std::filesystem::path& path() const;
  const MapInfo& info() const;
  void setInfo(const MapInfo& info);  // rewrites the meta rows (schema and software version are kept)

  // Runs `body` as one transaction: all of its writes land, or (on an exception, or a crash) none do.
  // Nested calls join the outer transaction.
  void transaction(const std::function<void()>& body);

  // Segments
  std::vector<Segment> segments() const;
  std::optional<Segment> segment(std::string_view name) const;
  std::optional<Segment> segment(std::int64_t id) const;
  std::int64_t addSegment(const Segment& segment);  // id is assigned; name must be new
  void renameSegment(std::int64_t id, std::string_view new_name);
  void removeSegment(std::int64_t id);  // with its keyframes and their edges

  // Keyframes
  std::int64_t addKeyframe(const Keyframe& keyframe);  // header.id is assigned
  std::int64_t keyframeCount() const;
  std::vector<KeyframeHeader> keyframeHeaders(std::int64_t segment_id) const;  // ordered by seq
  std::optional<KeyframeHeader> keyframeHeader(std::int64_t keyframe_id) const;
  FeatureSet loadFeatures(std::int64_t keyframe_id) const;  // throws NotFoundRecord / BadBlob / BadValue
  std::optional<EncodedImage> loadImage(std::int64_t keyframe_id) const;
  Keyframe loadKeyframe(std::int64_t keyframe_id) const;  // header + features + image
  void moveKeyframe(std::int64_t keyframe_id, std::int64_t segment_id, int seq);
  void removeKeyframe(std::int64_t keyframe_id);  // with its edges

  // Edges
  std::int64_t addEdge(const Edge& edge);
  std::vector<Edge> edgesFrom(std::int64_t keyframe_id) const;
  std::vector<Edge> edgesOfSegment(std::int64_t segment_id) const;  // edges with either end in the segment
  std::vector<Edge> edges() const;
  void removeEdge(std::int64_t edge_id);

  // Routes
  std::int64_t addRoute(const Route& route);  // name must be new; spans must name existing segments
  std::vector<Route> routes() const;
  std::optional<Route> route(std::string_view name) const;
  void removeRoute(std::int64_t route_id);

  // Edit history
  std::int64_t appendHistory(const EditRecord& record);  // utc and software_version filled in when empty
  std::vector<EditRecord> history() const;

  MapStoreStats stats() const;

 private:
  struct Impl;
  explicit MapStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ffi::mapformat
