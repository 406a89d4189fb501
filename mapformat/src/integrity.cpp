#include "ffi/mapformat/integrity.hpp"

#include <functional>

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
    }
  } catch (const MapFormatError& e) {
    report.problems.push_back({"open", e.what()});
  }
  return report;
}

}  // namespace ffi::mapformat
