#include "ffi/mapformat/integrity.hpp"

#include <cmath>
#include <functional>
#include <optional>

#include "ffi/mapformat/map_store.hpp"
#include "schema.hpp"

namespace ffi::mapformat {

using detail::Database;
using detail::Statement;

namespace {

void collect(Database& db, IntegrityReport& report, const std::string& check, const std::string& sql,
             const std::function<std::string(const Statement&)>& describe) {
  Statement st(db, sql);
  int shown = 0;
  std::int64_t more = 0;
  while (st.step()) {
    if (shown < 20) {
      report.problems.push_back({check, describe(st)});
      ++shown;
    } else {
      ++more;
    }
  }
  if (more) report.problems.push_back({check, std::to_string(more) + " more like the above"});
}

// Every REAL NOT NULL column must hold a finite number (SQLite stores NaN as NULL; text sneaks in by hand).
void checkNumericColumns(Database& db, IntegrityReport& report, const detail::SchemaSpec& schema) {
  for (const auto& table : schema.tables) {
    for (const auto& column : table.columns) {
      const std::string decl = column.declaration;
      const bool real = decl.rfind("REAL", 0) == 0;
      const bool integer = decl.rfind("INTEGER", 0) == 0;
      if (!real && !integer) continue;
      const bool nullable = decl.find("NOT NULL") == std::string::npos && decl.find("PRIMARY KEY") == std::string::npos;
      const std::string name = std::string(table.name) + "." + column.name;
      std::string condition = real ? "typeof(" + std::string(column.name) + ") NOT IN ('real', 'integer')"
                                   : "typeof(" + std::string(column.name) + ") != 'integer'";
      if (nullable) condition += " AND " + std::string(column.name) + " IS NOT NULL";
      if (real) condition += " OR abs(" + std::string(column.name) + ") > 1.7976931348623157e308";
      collect(db, report, "value",
              "SELECT rowid, typeof(" + std::string(column.name) + ") FROM " + table.name + " WHERE " + condition,
              [name](const Statement& st) {
                return name + " of row " + std::to_string(st.int64(0)) + " holds " + st.text(1) + ", not a finite number";
              });
    }
  }
}

void checkSessionBlobs(Database& db, IntegrityReport& report) {
  collect(db, report, "blob_size", "SELECT id, beam_count, length(ranges) FROM scans WHERE length(ranges) != 4 * beam_count",
          [](const Statement& st) {
            return "scans.ranges of row " + std::to_string(st.int64(0)) + " has " + std::to_string(st.int64(2)) +
                   " bytes for " + std::to_string(st.int64(1)) + " beams";
          });
  collect(db, report, "blob_size", "SELECT id FROM frames WHERE length(data) = 0",
          [](const Statement& st) { return "frames.data of row " + std::to_string(st.int64(0)) + " is empty"; });
}

void checkMapBlobs(Database& db, IntegrityReport& report) {
  collect(db, report, "blob_size",
          "SELECT k.id, k.feature_count, length(f.keypoints), length(f.scores), length(f.descriptors), "
          "CASE f.descriptor_encoding WHEN 'f32' THEN 4 WHEN 'f16' THEN 2 ELSE 1 END * f.descriptor_dim "
          "FROM keyframes k JOIN keyframe_features f ON f.keyframe_id = k.id "
          "WHERE length(f.keypoints) != 8 * k.feature_count OR length(f.scores) != 4 * k.feature_count "
          "OR length(f.descriptors) != k.feature_count * "
          "CASE f.descriptor_encoding WHEN 'f32' THEN 4 WHEN 'f16' THEN 2 ELSE 1 END * f.descriptor_dim",
          [](const Statement& st) {
            return "keyframe " + std::to_string(st.int64(0)) + " with " + std::to_string(st.int64(1)) +
                   " features has blobs of " + std::to_string(st.int64(2)) + " (keypoints), " +
                   std::to_string(st.int64(3)) + " (scores), " + std::to_string(st.int64(4)) +
                   " (descriptors) bytes; rows of " + std::to_string(st.int64(5)) + " descriptor bytes expected";
          });
  collect(db, report, "reference",
          "SELECT k.id FROM keyframes k LEFT JOIN keyframe_features f ON f.keyframe_id = k.id WHERE f.keyframe_id IS NULL",
          [](const Statement& st) { return "keyframe " + std::to_string(st.int64(0)) + " has no features row"; });
  collect(db, report, "reference",
          "SELECT e.id, e.from_keyframe, e.to_keyframe FROM edges e JOIN keyframes a ON a.id = e.from_keyframe "
          "JOIN keyframes b ON b.id = e.to_keyframe WHERE e.kind = 'temporal' AND a.segment_id != b.segment_id",
          [](const Statement& st) {
            return "temporal edge " + std::to_string(st.int64(0)) + " links keyframes " + std::to_string(st.int64(1)) +
                   " and " + std::to_string(st.int64(2)) + " of different segments";
          });
}

// What every reader of a map would refuse, found by reading the whole map as they do (the meta values,
// each segment's keyframe headers, every keyframe's features and image, the edges, routes and edit
// history), plus the values that readers further up refuse: a feature backend this build cannot
// extract, camera intrinsics that cannot project, routes that run backwards or loop back on themselves.
// A map `check` calls ok is a map every command opens.
void checkMapReads(const std::filesystem::path& path, IntegrityReport& report) {
  const auto problem = [&](const std::string& check, const std::string& message) { report.problems.push_back({check, message}); };
  const auto attempt = [&](const std::string& what, const std::function<void()>& read) {
    try {
      read();
    } catch (const std::exception& e) {
      problem("read", what + ": " + e.what());
    }
  };
  std::optional<MapStore> map;
  attempt("meta", [&] { map.emplace(MapStore::open(path)); });
  if (!map) return;
  const MapInfo& info = map->info();
  if (info.features.name != "xfeat" && info.features.name != "orb") {
    problem("value", "meta.feature_backend is '" + info.features.name + "', not a feature backend of this build (xfeat, orb): the map cannot be repeated");
  }
  if (const auto& c = info.camera) {
    const bool finite = std::isfinite(c->fx) && std::isfinite(c->fy) && std::isfinite(c->cx) && std::isfinite(c->cy);
    if (!finite || c->fx <= 0 || c->fy <= 0 || c->width <= 0 || c->height <= 0) {
      problem("value", "meta.camera_intrinsics: focal lengths and image size must be positive and finite (fx " + std::to_string(c->fx) + ", fy " +
                           std::to_string(c->fy) + ", " + std::to_string(c->width) + "x" + std::to_string(c->height) + ")");
    }
  }
  std::vector<Segment> segments;
  attempt("segments", [&] { segments = map->segments(); });
  int bad_keyframes = 0;
  for (const Segment& segment : segments) {
    std::vector<KeyframeHeader> headers;
    attempt("segment '" + segment.name + "'", [&] { headers = map->keyframeHeaders(segment.id); });
    for (const KeyframeHeader& h : headers) {
      const std::size_t before = report.problems.size();
      attempt("keyframe " + std::to_string(h.id) + " features", [&] { (void)map->loadFeatures(h.id); });
      attempt("keyframe " + std::to_string(h.id) + " image", [&] { (void)map->loadImage(h.id); });
      if (report.problems.size() > before && ++bad_keyframes > 20) {
        problem("read", "more keyframes unreadable; stopped after 20");
        return;
      }
    }
  }
  attempt("edges", [&] { (void)map->edges(); });
  attempt("edit history", [&] { (void)map->history(); });
  std::vector<Route> routes;
  attempt("routes", [&] { routes = map->routes(); });
  for (const Route& route : routes) {
    for (std::size_t i = 0; i < route.spans.size(); ++i) {
      const RouteSpan& span = route.spans[i];
      const std::string where = "route '" + route.name + "' span " + std::to_string(i + 1);
      if (span.first_seq && span.last_seq && *span.first_seq > *span.last_seq) {
        problem("value", where + " runs backwards (seq " + std::to_string(*span.first_seq) + " to " + std::to_string(*span.last_seq) +
                             "): a repeat drives a route forwards only");
      }
      if (i > 0 && route.spans[i - 1].segment_id == span.segment_id) {
        problem("value", where + " repeats the segment of the span before it: the route loops back on itself (drive it as two routes, or split the segment)");
      }
    }
  }
}

}  // namespace

IntegrityReport checkIntegrity(const std::filesystem::path& path) {
  IntegrityReport report;
  report.file = path;
  try {
    const FileProbe probe = probeFile(path);
    report.kind = probe.kind;
    report.schema_version = probe.schema_version;
    Database db = detail::openVerified(path, probe.kind, detail::OpenMode::ReadOnly);
    collect(db, report, "sqlite", "PRAGMA integrity_check", [](const Statement& st) { return st.text(0); });
    if (report.problems.size() == 1 && report.problems.front().message == "ok") report.problems.clear();
    if (!report.ok()) return report;  // the remaining checks would only trip over the damage
    collect(db, report, "foreign_keys", "PRAGMA foreign_key_check", [](const Statement& st) {
      return "row " + std::to_string(st.int64(1)) + " of " + st.text(0) + " refers to a missing row of " + st.text(2);
    });
    const auto& schema = detail::schemaFor(probe.kind);
    checkNumericColumns(db, report, schema);
    if (probe.kind == FileKind::Session) {
      checkSessionBlobs(db, report);
    } else {
      checkMapBlobs(db, report);
      if (report.ok()) checkMapReads(path, report);  // after the blob checks: those name the damage more precisely
    }
  } catch (const MapFormatError& e) {
    report.problems.push_back({"open", e.what()});
  }
  return report;
}

}  // namespace ffi::mapformat
