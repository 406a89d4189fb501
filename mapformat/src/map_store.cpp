#include "ffi/mapformat/map_store.hpp"

#include <cmath>
#include <cstring>

#include "ffi/version.hpp"
#include "map_meta.hpp"
#include "schema.hpp"
#include "value_codec.hpp"

namespace ffi::mapformat {

using detail::Database;
using detail::Statement;

struct MapStore::Impl {
  Impl(Database database, MapInfo map_info, bool can_write) : db(std::move(database)), info(std::move(map_info)), writable(can_write) {}
  // A map is written in WAL mode (fast, safe appends) and left in rollback mode when its writer closes:
  // readers of a finished map then create no -wal/-shm files (one user's `inspect` used to leave files
  // that locked the owner out of `edit`), and a copy on a read-only mount reads like any file. Not
  // possible while another connection has it open: then it stays WAL, which readers handle too.
  ~Impl() {
    if (!writable || !db.handle()) return;
    sqlite3_busy_timeout(db.handle(), 0);
    sqlite3_exec(db.handle(), "PRAGMA journal_mode = DELETE", nullptr, nullptr, nullptr);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  Database db;
  MapInfo info;
  bool writable = false;
  mutable MapStoreStats stats;
};

namespace {

constexpr const char* kHeaderColumns =
    "SELECT id, segment_id, seq, stamp_ns, image_width, image_height, feature_count, odom_x, odom_y, odom_theta, "
    "gt_x, gt_y, gt_theta FROM keyframes";
constexpr const char* kEdgeColumns =
    "SELECT id, kind, from_keyframe, to_keyframe, flow_mean, flow_median, flow_mode, matches, inliers, scale_ratio, "
    "flow_statistic FROM edges";

KeyframeHeader decodeHeader(Statement& st, const Database& db) {
  KeyframeHeader h;
  h.id = st.int64(0);
  st.setRowLabel("keyframe " + std::to_string(h.id));
  h.segment_id = st.int64(1);
  h.seq = st.integer(2);
  h.stamp_ns = st.int64(3);
  h.image_width = st.integer(4);
  h.image_height = st.integer(5);
  h.feature_count = st.integer(6);
  h.odom = Pose2D{st.real(7), st.real(8), st.real(9)};
  const auto gx = st.optionalReal(10), gy = st.optionalReal(11), gt = st.optionalReal(12);
  if (gx && gy && gt) {
    h.ground_truth = Pose2D{*gx, *gy, *gt};
  } else if (gx || gy || gt) {
    throw MapFormatError(ErrorKind::BadValue, db.path(),
                         "keyframe " + std::to_string(h.id) + " has a partial ground-truth pose (some of gt_x, gt_y, gt_theta NULL)",
                         "run `ffi-map check`");
  }
  return h;
}

Edge decodeEdge(Statement& st, const Database& db) {
  Edge e;
  e.id = st.int64(0);
  st.setRowLabel("edge " + std::to_string(e.id));
  const std::string kind = st.text(1);
  if (kind != "temporal" && kind != "junction") {
    throw MapFormatError(ErrorKind::BadValue, db.path(), "edge " + std::to_string(e.id) + " has unknown kind '" + kind + "'");
  }
  e.kind = kind == "temporal" ? EdgeKind::Temporal : EdgeKind::Junction;
  e.from_keyframe = st.int64(2);
  e.to_keyframe = st.int64(3);
  e.flow_mean = st.optionalReal(4);
  e.flow_median = st.real(5);
  e.flow_mode = st.real(6);
  e.matches = st.integer(7);
  e.inliers = st.integer(8);
  e.scale_ratio = st.real(9);
  const std::string statistic = st.text(10);
  const auto parsed = edgeFlowStatisticFromString(statistic);
  if (!parsed) {
    throw MapFormatError(ErrorKind::BadValue, db.path(), "edge " + std::to_string(e.id) + " has unknown flow statistic '" + statistic + "'",
                         "run `ffi-map check`");
  }
  e.flow_statistic = *parsed;
  if (e.flow_statistic == EdgeFlowStatistic::Mean && !e.flow_mean) {
    throw MapFormatError(ErrorKind::BadValue, db.path(), "edge " + std::to_string(e.id) + " takes the mean as its flow but has no flow_mean",
                         "run `ffi-map check`");
  }
  return e;
}

Segment decodeSegment(Statement& st) {
  Segment s;
  s.id = st.int64(0);
  s.name = st.text(1);
  s.source_session = st.text(2);
  s.created_utc = st.text(3);
  return s;
}

[[noreturn]] void badBlob(const Database& db, std::int64_t id, const std::string& column, std::size_t got,
                          std::size_t expected) {
  throw MapFormatError(ErrorKind::BadBlob, db.path(),
                       "keyframe " + std::to_string(id) + ": " + column + " has " + std::to_string(got) +
                           " bytes, expected " + std::to_string(expected),
                       "the file is damaged or was written by a faulty tool; run `ffi-map check`");
}

void validateFeatures(const Database& db, const FeatureSet& f) {
  const std::size_t n = f.keypoints.size();
  if (f.scores.size() != n) {
    throw MapFormatError(ErrorKind::InvalidArgument, db.path(),
                         "feature set has " + std::to_string(n) + " keypoints but " + std::to_string(f.scores.size()) + " scores");
  }
  if (f.descriptors.size() != n * descriptorRowBytes(f.encoding, f.descriptor_dim)) {
    throw MapFormatError(ErrorKind::InvalidArgument, db.path(),
                         "descriptor blob has " + std::to_string(f.descriptors.size()) + " bytes, expected " +
                             std::to_string(n) + " rows of " + std::to_string(descriptorRowBytes(f.encoding, f.descriptor_dim)));
  }
  for (const Keypoint& k : f.keypoints) {
    if (!std::isfinite(k.x) || !std::isfinite(k.y)) {
      throw MapFormatError(ErrorKind::InvalidArgument, db.path(), "refusing to store a keypoint with NaN or infinite coordinates");
    }
  }
}

std::vector<std::uint8_t> keypointsToBlob(const std::vector<Keypoint>& keypoints) {
  static_assert(sizeof(Keypoint) == 2 * sizeof(float));
  std::vector<std::uint8_t> blob(keypoints.size() * sizeof(Keypoint));
  if (!blob.empty()) std::memcpy(blob.data(), keypoints.data(), blob.size());
  return blob;
}

std::int64_t requireSegmentId(const Database& db, std::int64_t id) {
  Statement st(db, "SELECT 1 FROM segments WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) {
    throw MapFormatError(ErrorKind::NotFoundRecord, db.path(), "no segment with id " + std::to_string(id),
                         "list the segments with `ffi-map inspect`");
  }
  return id;
}

void requireKeyframeId(const Database& db, std::int64_t id) {
  Statement st(db, "SELECT 1 FROM keyframes WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) {
    throw MapFormatError(ErrorKind::NotFoundRecord, db.path(), "no keyframe with id " + std::to_string(id),
                         "list the keyframes with `ffi-map inspect`");
  }
}

}  // namespace

MapStore::MapStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MapStore::~MapStore() = default;
MapStore::MapStore(MapStore&&) noexcept = default;
MapStore& MapStore::operator=(MapStore&&) noexcept = default;

MapStore MapStore::create(const std::filesystem::path& path, MapInfo info, bool overwrite) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    if (!overwrite) {
      throw MapFormatError(ErrorKind::InvalidArgument, path, "already exists; refusing to overwrite a map",
                           "choose another output path, or pass --force");
    }
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix, ec);
  }
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  Database db(path, detail::OpenMode::Create);
  db.exec("PRAGMA journal_mode = WAL");
  db.exec("PRAGMA foreign_keys = ON");
  info.schema_version = kMapSchemaVersion;
  info.software_version = kSoftwareVersion;
  if (info.map_id.empty()) info.map_id = detail::randomHexId();
  if (info.created_utc.empty()) info.created_utc = detail::utcNow();
  {
    detail::Transaction tx(db);
    detail::createSchema(db, detail::mapSchema());
    detail::writeMeta(db, detail::mapInfoToMeta(info));
    tx.commit();
  }
  return MapStore(std::make_unique<Impl>(std::move(db), std::move(info), /*can_write=*/true));
}

MapStore MapStore::open(const std::filesystem::path& path, MapAccess access) {
  Database db = detail::openVerified(path, FileKind::Map,
                                     access == MapAccess::ReadOnly ? detail::OpenMode::ReadOnly : detail::OpenMode::ReadWrite);
  MapInfo info = detail::mapInfoFromMeta(db, detail::readMeta(db));
  return MapStore(std::make_unique<Impl>(std::move(db), std::move(info), access != MapAccess::ReadOnly));
}

const std::filesystem::path& MapStore::path() const { return impl_->db.path(); }
const MapInfo& MapStore::info() const { return impl_->info; }

void MapStore::setInfo(const MapInfo& info) {
  MapInfo updated = info;
  updated.schema_version = impl_->info.schema_version;
  updated.software_version = impl_->info.software_version;
  updated.map_id = impl_->info.map_id;
  detail::Savepoint sp(impl_->db);
  detail::writeMeta(impl_->db, detail::mapInfoToMeta(updated));
  sp.release();
  impl_->info = std::move(updated);
}

void MapStore::transaction(const std::function<void()>& body) {
  detail::Savepoint sp(impl_->db);
  body();
  sp.release();
}

// ------------------------------------------------------------------------------------------------ segments

std::vector<Segment> MapStore::segments() const {
  Statement st(impl_->db, "SELECT id, name, source_session, created_utc FROM segments ORDER BY id");
  std::vector<Segment> out;
  while (st.step()) out.push_back(decodeSegment(st));
  return out;
}

std::optional<Segment> MapStore::segment(std::string_view name) const {
  Statement st(impl_->db, "SELECT id, name, source_session, created_utc FROM segments WHERE name = ?");
  st.bind(1, name);
  if (!st.step()) return std::nullopt;
  return decodeSegment(st);
}

std::optional<Segment> MapStore::segment(std::int64_t id) const {
  Statement st(impl_->db, "SELECT id, name, source_session, created_utc FROM segments WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return decodeSegment(st);
}

std::int64_t MapStore::addSegment(const Segment& s) {
  if (s.name.empty()) throw MapFormatError(ErrorKind::InvalidArgument, path(), "a segment needs a name");
  if (segment(s.name)) {
    throw MapFormatError(ErrorKind::InvalidArgument, path(), "a segment named '" + s.name + "' already exists",
                         "choose another name");
  }
  Statement st(impl_->db, "INSERT INTO segments (name, source_session, created_utc) VALUES (?, ?, ?)");
  st.bind(1, s.name).bind(2, s.source_session).bind(3, s.created_utc.empty() ? detail::utcNow() : s.created_utc);
  st.run();
  return impl_->db.lastInsertId();
}

void MapStore::renameSegment(std::int64_t id, std::string_view new_name) {
  requireSegmentId(impl_->db, id);
  if (new_name.empty()) throw MapFormatError(ErrorKind::InvalidArgument, path(), "a segment needs a name");
  if (auto other = segment(new_name); other && other->id != id) {
    throw MapFormatError(ErrorKind::InvalidArgument, path(), "a segment named '" + std::string(new_name) + "' already exists",
                         "choose another name");
  }
  Statement st(impl_->db, "UPDATE segments SET name = ? WHERE id = ?");
  st.bind(1, new_name).bind(2, id);
  st.run();
}

void MapStore::removeSegment(std::int64_t id) {
  requireSegmentId(impl_->db, id);
  Statement used(impl_->db, "SELECT r.name FROM route_spans s JOIN routes r ON r.id = s.route_id WHERE s.segment_id = ?");
  used.bind(1, id);
  if (used.step()) {
    throw MapFormatError(ErrorKind::InvalidArgument, path(),
                         "segment " + std::to_string(id) + " is used by route '" + used.text(0) + "'",
                         "remove the route first");
  }
  Statement st(impl_->db, "DELETE FROM segments WHERE id = ?");
  st.bind(1, id);
  st.run();
}

// ----------------------------------------------------------------------------------------------- keyframes

std::int64_t MapStore::addKeyframe(const Keyframe& kf) {
  auto& db = impl_->db;
  const KeyframeHeader& h = kf.header;
  requireSegmentId(db, h.segment_id);
  validateFeatures(db, kf.features);
  detail::Savepoint sp(db);
  Statement header(db,
                   "INSERT INTO keyframes (segment_id, seq, stamp_ns, image_width, image_height, feature_count, odom_x, "
                   "odom_y, odom_theta, gt_x, gt_y, gt_theta) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  header.bind(1, h.segment_id).bind(2, h.seq).bind(3, h.stamp_ns).bind(4, h.image_width).bind(5, h.image_height);
  header.bind(6, static_cast<std::int64_t>(kf.features.keypoints.size()));
  header.bind(7, h.odom.x).bind(8, h.odom.y).bind(9, h.odom.theta);
  if (h.ground_truth) {
    header.bind(10, h.ground_truth->x).bind(11, h.ground_truth->y).bind(12, h.ground_truth->theta);
  } else {
    header.bindNull(10).bindNull(11).bindNull(12);
  }
  header.run();
  const std::int64_t id = db.lastInsertId();

  const FeatureSet& f = kf.features;
  Statement features(db,
                     "INSERT INTO keyframe_features (keyframe_id, keypoints, scores, descriptor_encoding, descriptor_dim, "
                     "descriptors) VALUES (?, ?, ?, ?, ?, ?)");
  features.bind(1, id).bind(2, keypointsToBlob(f.keypoints)).bind(3, detail::floatsToBlob(f.scores));
  features.bind(4, toString(f.encoding)).bind(5, f.descriptor_dim).bind(6, std::span(f.descriptors));
  features.run();

  if (!kf.image.empty()) {
    Statement image(db, "INSERT INTO keyframe_images (keyframe_id, encoding, data) VALUES (?, ?, ?)");
    image.bind(1, id).bind(2, kf.image_encoding).bind(3, std::span(kf.image));
    image.run();
  }
  sp.release();
  return id;
}

std::int64_t MapStore::keyframeCount() const {
  Statement st(impl_->db, "SELECT count(*) FROM keyframes");
  st.step();
  return st.int64(0);
}

std::vector<KeyframeHeader> MapStore::keyframeHeaders(std::int64_t segment_id) const {
  Statement st(impl_->db, std::string(kHeaderColumns) + " WHERE segment_id = ? ORDER BY seq");
  st.bind(1, segment_id);
  std::vector<KeyframeHeader> out;
  while (st.step()) out.push_back(decodeHeader(st, impl_->db));
  impl_->stats.header_rows += static_cast<std::int64_t>(out.size());
  return out;
}

std::optional<KeyframeHeader> MapStore::keyframeHeader(std::int64_t keyframe_id) const {
  Statement st(impl_->db, std::string(kHeaderColumns) + " WHERE id = ?");
  st.bind(1, keyframe_id);
  if (!st.step()) return std::nullopt;
  ++impl_->stats.header_rows;
  return decodeHeader(st, impl_->db);
}

FeatureSet MapStore::loadFeatures(std::int64_t keyframe_id) const {
  const auto& db = impl_->db;
  Statement st(db,
               "SELECT k.feature_count, f.keypoints, f.scores, f.descriptor_encoding, f.descriptor_dim, f.descriptors "
               "FROM keyframes k LEFT JOIN keyframe_features f ON f.keyframe_id = k.id WHERE k.id = ?");
  st.bind(1, keyframe_id);
  if (!st.step()) {
    throw MapFormatError(ErrorKind::NotFoundRecord, db.path(), "no keyframe with id " + std::to_string(keyframe_id));
  }
  st.setRowLabel("keyframe " + std::to_string(keyframe_id));
  if (st.isNull(1)) {
    throw MapFormatError(ErrorKind::MissingTable, db.path(),
                         "keyframe " + std::to_string(keyframe_id) + " has no row in keyframe_features", "run `ffi-map check`");
  }
  const auto n = static_cast<std::size_t>(std::max(0, st.integer(0)));
  FeatureSet f;
  const std::string encoding = st.text(3);
  const auto parsed = descriptorEncodingFromString(encoding);
  if (!parsed) {
    throw MapFormatError(ErrorKind::BadValue, db.path(),
                         "keyframe " + std::to_string(keyframe_id) + " has unknown descriptor encoding '" + encoding + "'");
  }
  f.encoding = *parsed;
  f.descriptor_dim = st.integer(4);

  auto keypoints = st.blob(1);
  if (keypoints.size() != n * sizeof(Keypoint)) badBlob(db, keyframe_id, "keypoints", keypoints.size(), n * sizeof(Keypoint));
  f.keypoints.resize(n);
  if (n) std::memcpy(f.keypoints.data(), keypoints.data(), keypoints.size());
  for (const Keypoint& k : f.keypoints) {
    if (!std::isfinite(k.x) || !std::isfinite(k.y)) {
      throw MapFormatError(ErrorKind::BadValue, db.path(),
                           "keyframe " + std::to_string(keyframe_id) + " has a keypoint with NaN or infinite coordinates",
                           "run `ffi-map check`");
    }
  }
  auto scores = st.blob(2);
  if (scores.size() != n * sizeof(float)) badBlob(db, keyframe_id, "scores", scores.size(), n * sizeof(float));
  f.scores = detail::blobToFloats(db, scores, n, "scores");
  f.descriptors = st.blob(5);
  const std::size_t expected = n * descriptorRowBytes(f.encoding, f.descriptor_dim);
  if (f.descriptors.size() != expected) badBlob(db, keyframe_id, "descriptors", f.descriptors.size(), expected);

  ++impl_->stats.feature_loads;
  impl_->stats.feature_bytes += static_cast<std::int64_t>(keypoints.size() + scores.size() + f.descriptors.size());
  return f;
}

std::optional<EncodedImage> MapStore::loadImage(std::int64_t keyframe_id) const {
  Statement st(impl_->db, "SELECT encoding, data FROM keyframe_images WHERE keyframe_id = ?");
  st.bind(1, keyframe_id);
  if (!st.step()) return std::nullopt;
  ++impl_->stats.image_loads;
  return EncodedImage{st.text(0), st.blob(1)};
}

Keyframe MapStore::loadKeyframe(std::int64_t keyframe_id) const {
  auto header = keyframeHeader(keyframe_id);
  if (!header) {
    throw MapFormatError(ErrorKind::NotFoundRecord, path(), "no keyframe with id " + std::to_string(keyframe_id));
  }
  Keyframe kf;
  kf.header = *header;
  kf.features = loadFeatures(keyframe_id);
  if (auto image = loadImage(keyframe_id)) {
    kf.image_encoding = std::move(image->encoding);
    kf.image = std::move(image->data);
  }
  return kf;
}

void MapStore::moveKeyframe(std::int64_t keyframe_id, std::int64_t segment_id, int seq) {
  requireKeyframeId(impl_->db, keyframe_id);
  requireSegmentId(impl_->db, segment_id);
  Statement st(impl_->db, "UPDATE keyframes SET segment_id = ?, seq = ? WHERE id = ?");
  st.bind(1, segment_id).bind(2, seq).bind(3, keyframe_id);
  st.run();
}

void MapStore::removeKeyframe(std::int64_t keyframe_id) {
  requireKeyframeId(impl_->db, keyframe_id);
  Statement st(impl_->db, "DELETE FROM keyframes WHERE id = ?");
  st.bind(1, keyframe_id);
  st.run();
}

// --------------------------------------------------------------------------------------------------- edges

std::int64_t MapStore::addEdge(const Edge& e) {
  requireKeyframeId(impl_->db, e.from_keyframe);
  requireKeyframeId(impl_->db, e.to_keyframe);
  Statement st(impl_->db,
               "INSERT INTO edges (kind, from_keyframe, to_keyframe, flow_mean, flow_median, flow_mode, matches, inliers, "
               "scale_ratio, flow_statistic) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (e.flow_statistic == EdgeFlowStatistic::Mean && !e.flow_mean) {
    throw MapFormatError(ErrorKind::InvalidArgument, impl_->db.path(), "an edge taking the mean as its flow needs flow_mean");
  }
  st.bind(1, toString(e.kind)).bind(2, e.from_keyframe).bind(3, e.to_keyframe).bind(4, e.flow_mean);
  st.bind(5, e.flow_median).bind(6, e.flow_mode).bind(7, e.matches).bind(8, e.inliers).bind(9, e.scale_ratio);
  st.bind(10, toString(e.flow_statistic));
  st.run();
  return impl_->db.lastInsertId();
}

std::vector<Edge> MapStore::edgesFrom(std::int64_t keyframe_id) const {
  Statement st(impl_->db, std::string(kEdgeColumns) + " WHERE from_keyframe = ? ORDER BY id");
  st.bind(1, keyframe_id);
  std::vector<Edge> out;
  while (st.step()) out.push_back(decodeEdge(st, impl_->db));
  return out;
}

std::vector<Edge> MapStore::edgesOfSegment(std::int64_t segment_id) const {
  Statement st(impl_->db, std::string(kEdgeColumns) +
                              " WHERE from_keyframe IN (SELECT id FROM keyframes WHERE segment_id = ?1)"
                              " OR to_keyframe IN (SELECT id FROM keyframes WHERE segment_id = ?1) ORDER BY id");
  st.bind(1, segment_id);
  std::vector<Edge> out;
  while (st.step()) out.push_back(decodeEdge(st, impl_->db));
  return out;
}

std::vector<Edge> MapStore::edges() const {
  Statement st(impl_->db, std::string(kEdgeColumns) + " ORDER BY id");
  std::vector<Edge> out;
  while (st.step()) out.push_back(decodeEdge(st, impl_->db));
  return out;
}

void MapStore::removeEdge(std::int64_t edge_id) {
  Statement st(impl_->db, "DELETE FROM edges WHERE id = ?");
  st.bind(1, edge_id);
  st.run();
}

// -------------------------------------------------------------------------------------------------- routes

std::int64_t MapStore::addRoute(const Route& r) {
  auto& db = impl_->db;
  if (r.name.empty()) throw MapFormatError(ErrorKind::InvalidArgument, path(), "a route needs a name");
  if (route(r.name)) {
    throw MapFormatError(ErrorKind::InvalidArgument, path(), "a route named '" + r.name + "' already exists",
                         "choose another name");
  }
  if (r.spans.empty()) throw MapFormatError(ErrorKind::InvalidArgument, path(), "route '" + r.name + "' has no segments");
  for (const RouteSpan& span : r.spans) requireSegmentId(db, span.segment_id);
  detail::Savepoint sp(db);
  Statement st(db, "INSERT INTO routes (name, created_utc) VALUES (?, ?)");
  st.bind(1, r.name).bind(2, detail::utcNow());
  st.run();
  const std::int64_t id = db.lastInsertId();
  Statement span_st(db, "INSERT INTO route_spans (route_id, position, segment_id, first_seq, last_seq) VALUES (?, ?, ?, ?, ?)");
  for (std::size_t i = 0; i < r.spans.size(); ++i) {
    const RouteSpan& span = r.spans[i];
    span_st.bind(1, id).bind(2, static_cast<std::int64_t>(i)).bind(3, span.segment_id);
    span_st.bind(4, span.first_seq).bind(5, span.last_seq);
    span_st.run();
  }
  sp.release();
  return id;
}

std::vector<Route> MapStore::routes() const {
  Statement st(impl_->db, "SELECT id, name FROM routes ORDER BY id");
  std::vector<Route> out;
  while (st.step()) out.push_back(Route{st.int64(0), st.text(1), {}});
  Statement spans(impl_->db,
                  "SELECT segment_id, first_seq, last_seq FROM route_spans WHERE route_id = ? ORDER BY position");
  for (Route& r : out) {
    spans.bind(1, r.id);
    while (spans.step()) {
      RouteSpan span;
      span.segment_id = spans.int64(0);
      if (!spans.isNull(1)) span.first_seq = spans.integer(1);
      if (!spans.isNull(2)) span.last_seq = spans.integer(2);
      r.spans.push_back(span);
    }
    spans.reset();
  }
  return out;
}

std::optional<Route> MapStore::route(std::string_view name) const {
  for (Route& r : routes()) {
    if (r.name == name) return std::move(r);
  }
  return std::nullopt;
}

void MapStore::removeRoute(std::int64_t route_id) {
  Statement st(impl_->db, "DELETE FROM routes WHERE id = ?");
  st.bind(1, route_id);
  st.run();
}

// -------------------------------------------------------------------------------------------- edit history

std::int64_t MapStore::appendHistory(const EditRecord& record) {
  Statement st(impl_->db, "INSERT INTO edit_history (utc, command, parameters, software_version) VALUES (?, ?, ?, ?)");
  st.bind(1, record.utc.empty() ? detail::utcNow() : record.utc).bind(2, record.command);
  st.bind(3, record.parameters_json.empty() ? "{}" : record.parameters_json);
  st.bind(4, record.software_version.empty() ? std::string(kSoftwareVersion) : record.software_version);
  st.run();
  return impl_->db.lastInsertId();
}

std::vector<EditRecord> MapStore::history() const {
  Statement st(impl_->db, "SELECT id, utc, command, parameters, software_version FROM edit_history ORDER BY id");
  std::vector<EditRecord> out;
  while (st.step()) out.push_back(EditRecord{st.int64(0), st.text(1), st.text(2), st.text(3), st.text(4)});
  return out;
}

MapStoreStats MapStore::stats() const { return impl_->stats; }

}  // namespace ffi::mapformat
