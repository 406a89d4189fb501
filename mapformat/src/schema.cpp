#include "schema.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <functional>

namespace ffi::mapformat::detail {

namespace {

// PRAGMA application_id values: "FFVS" and "FFVM" in ASCII.
constexpr std::int64_t kSessionApplicationId = 0x46465653;
constexpr std::int64_t kMapApplicationId = 0x4646564D;

const TableSpec kMetaTable{"meta", {{"key", "TEXT PRIMARY KEY"}, {"value", "TEXT NOT NULL"}}};

SchemaSpec makeSessionSchema() {
  return SchemaSpec{
      FileKind::Session,
      kSessionSchemaVersion,
      kSessionApplicationId,
      {kMetaTable,
       {"frames",
        {{"id", "INTEGER PRIMARY KEY"},
         {"stamp_ns", "INTEGER NOT NULL"},
         {"width", "INTEGER NOT NULL CHECK (width > 0)"},
         {"height", "INTEGER NOT NULL CHECK (height > 0)"},
         {"encoding", "TEXT NOT NULL"},
         {"data", "BLOB NOT NULL"}}},
       {"scans",
        {{"id", "INTEGER PRIMARY KEY"},
         {"stamp_ns", "INTEGER NOT NULL"},
         {"angle_min", "REAL NOT NULL"},
         {"angle_increment", "REAL NOT NULL"},
         {"range_min", "REAL NOT NULL"},
         {"range_max", "REAL NOT NULL"},
         {"beam_count", "INTEGER NOT NULL CHECK (beam_count >= 0)"},
         {"ranges", "BLOB NOT NULL"}}},
       {"odometry",
        {{"id", "INTEGER PRIMARY KEY"},
         {"stamp_ns", "INTEGER NOT NULL"},
         {"x", "REAL NOT NULL"},
         {"y", "REAL NOT NULL"},
         {"theta", "REAL NOT NULL"},
         {"v", "REAL NOT NULL"},
         {"omega", "REAL NOT NULL"}}},
       {"commands",
        {{"id", "INTEGER PRIMARY KEY"},
         {"stamp_ns", "INTEGER NOT NULL"},
         {"v", "REAL NOT NULL"},
         {"omega", "REAL NOT NULL"},
         {"source", "TEXT NOT NULL"}}},
       {"ground_truth",
        {{"id", "INTEGER PRIMARY KEY"},
         {"stamp_ns", "INTEGER NOT NULL"},
         {"x", "REAL NOT NULL"},
         {"y", "REAL NOT NULL"},
         {"theta", "REAL NOT NULL"}}},
       {"events",
        {{"id", "INTEGER PRIMARY KEY"},
         {"stamp_ns", "INTEGER NOT NULL"},
         {"level", "TEXT NOT NULL CHECK (level IN ('info', 'warning', 'error'))"},
         {"kind", "TEXT NOT NULL"},
         {"message", "TEXT NOT NULL"}}}},
      {"CREATE INDEX frames_by_stamp ON frames (stamp_ns)",
       "CREATE INDEX scans_by_stamp ON scans (stamp_ns)",
       "CREATE INDEX odometry_by_stamp ON odometry (stamp_ns)",
       "CREATE INDEX ground_truth_by_stamp ON ground_truth (stamp_ns)"}};
}

SchemaSpec makeMapSchema() {
  return SchemaSpec{
      FileKind::Map,
      kMapSchemaVersion,
      kMapApplicationId,
      {kMetaTable,
       {"segments",
        {{"id", "INTEGER PRIMARY KEY"},
         {"name", "TEXT NOT NULL UNIQUE"},
         {"source_session", "TEXT NOT NULL DEFAULT ''"},
         {"created_utc", "TEXT NOT NULL"}}},
       {"keyframes",
        {{"id", "INTEGER PRIMARY KEY"},
         {"segment_id", "INTEGER NOT NULL REFERENCES segments (id) ON DELETE CASCADE"},
         {"seq", "INTEGER NOT NULL"},
         {"stamp_ns", "INTEGER NOT NULL"},
         {"image_width", "INTEGER NOT NULL"},
         {"image_height", "INTEGER NOT NULL"},
         {"feature_count", "INTEGER NOT NULL CHECK (feature_count >= 0)"},
         {"odom_x", "REAL NOT NULL"},
         {"odom_y", "REAL NOT NULL"},
         {"odom_theta", "REAL NOT NULL"},
         {"gt_x", "REAL"},
         {"gt_y", "REAL"},
         {"gt_theta", "REAL"}},
        "UNIQUE (segment_id, seq)"},
       {"keyframe_features",
        {{"keyframe_id", "INTEGER PRIMARY KEY REFERENCES keyframes (id) ON DELETE CASCADE"},
         {"keypoints", "BLOB NOT NULL"},
         {"scores", "BLOB NOT NULL"},
         {"descriptor_encoding", "TEXT NOT NULL CHECK (descriptor_encoding IN ('f32', 'f16', 'i8', 'binary'))"},
         {"descriptor_dim", "INTEGER NOT NULL CHECK (descriptor_dim >= 0)"},
         {"descriptors", "BLOB NOT NULL"}}},
       {"keyframe_images",
        {{"keyframe_id", "INTEGER PRIMARY KEY REFERENCES keyframes (id) ON DELETE CASCADE"},
         {"encoding", "TEXT NOT NULL"},
         {"data", "BLOB NOT NULL"}}},
       {"edges",
        {{"id", "INTEGER PRIMARY KEY"},
         {"kind", "TEXT NOT NULL CHECK (kind IN ('temporal', 'junction'))"},
         {"from_keyframe", "INTEGER NOT NULL REFERENCES keyframes (id) ON DELETE CASCADE"},
         {"to_keyframe", "INTEGER NOT NULL REFERENCES keyframes (id) ON DELETE CASCADE"},
         {"flow_mean", "REAL"},
         {"flow_median", "REAL NOT NULL"},
         {"flow_mode", "REAL NOT NULL"},
         {"matches", "INTEGER NOT NULL"},
         {"inliers", "INTEGER NOT NULL"},
         {"scale_ratio", "REAL NOT NULL"},
         {"flow_statistic", "TEXT NOT NULL CHECK (flow_statistic IN ('mean', 'median', 'mode'))"}},
        "UNIQUE (kind, from_keyframe, to_keyframe)"},
       {"routes",
        {{"id", "INTEGER PRIMARY KEY"}, {"name", "TEXT NOT NULL UNIQUE"}, {"created_utc", "TEXT NOT NULL"}}},
       {"route_spans",
        {{"route_id", "INTEGER NOT NULL REFERENCES routes (id) ON DELETE CASCADE"},
         {"position", "INTEGER NOT NULL"},
         {"segment_id", "INTEGER NOT NULL REFERENCES segments (id)"},
         {"first_seq", "INTEGER"},
         {"last_seq", "INTEGER"}},
        "PRIMARY KEY (route_id, position)"},
       {"edit_history",
        {{"id", "INTEGER PRIMARY KEY"},
         {"utc", "TEXT NOT NULL"},
         {"command", "TEXT NOT NULL"},
         {"parameters", "TEXT NOT NULL"},
         {"software_version", "TEXT NOT NULL"}}}},
      {"CREATE INDEX keyframes_by_segment ON keyframes (segment_id, seq)",
       "CREATE INDEX edges_by_from ON edges (from_keyframe)",
       "CREATE INDEX edges_by_to ON edges (to_keyframe)"}};
}

std::string createTableSql(const TableSpec& table) {
  std::string sql = std::string("CREATE TABLE ") + table.name + " (";
  for (std::size_t i = 0; i < table.columns.size(); ++i) {
    if (i) sql += ", ";
    sql += std::string(table.columns[i].name) + " " + table.columns[i].declaration;
  }
  if (*table.table_constraints) sql += std::string(", ") + table.table_constraints;
  return sql + ")";
}

// Migrations from version v to v + 1, index v - 1, each run inside the opening transaction. A step
// writes its own SQL (not the current schema's, which a later version changes again); a new version
// appends its step here and bumps k*SchemaVersion.
using Migration = std::function<void(Database&)>;

// Map 1 -> 2: descriptors may be int8 ('i8'); edges.flow_mean becomes the mean (NULL where unknown) and
// edges.flow_statistic names the statistic taken as the edge's flow. Schema 1's builder stored that
// statistic's value in flow_mean, bit for bit a copy of flow_mode (the default) or flow_median; such an edge
// migrates with flow_statistic 'mode' (or 'median') and flow_mean NULL, any other with 'mean'.
void migrateMap1To2(Database& db) {
  db.exec("CREATE TABLE keyframe_features_2 (keyframe_id INTEGER PRIMARY KEY REFERENCES keyframes (id) ON DELETE CASCADE, "
          "keypoints BLOB NOT NULL, scores BLOB NOT NULL, "
          "descriptor_encoding TEXT NOT NULL CHECK (descriptor_encoding IN ('f32', 'f16', 'i8', 'binary')), "
          "descriptor_dim INTEGER NOT NULL CHECK (descriptor_dim >= 0), descriptors BLOB NOT NULL)");
  db.exec("INSERT INTO keyframe_features_2 (keyframe_id, keypoints, scores, descriptor_encoding, descriptor_dim, descriptors) "
          "SELECT keyframe_id, keypoints, scores, descriptor_encoding, descriptor_dim, descriptors FROM keyframe_features");
  db.exec("DROP TABLE keyframe_features");
  db.exec("ALTER TABLE keyframe_features_2 RENAME TO keyframe_features");
  db.exec("CREATE TABLE edges_2 (id INTEGER PRIMARY KEY, kind TEXT NOT NULL CHECK (kind IN ('temporal', 'junction')), "
          "from_keyframe INTEGER NOT NULL REFERENCES keyframes (id) ON DELETE CASCADE, "
          "to_keyframe INTEGER NOT NULL REFERENCES keyframes (id) ON DELETE CASCADE, "
          "flow_mean REAL, flow_median REAL NOT NULL, flow_mode REAL NOT NULL, matches INTEGER NOT NULL, inliers INTEGER NOT NULL, "
          "scale_ratio REAL NOT NULL, flow_statistic TEXT NOT NULL CHECK (flow_statistic IN ('mean', 'median', 'mode')), "
          "UNIQUE (kind, from_keyframe, to_keyframe))");
  db.exec("INSERT INTO edges_2 (id, kind, from_keyframe, to_keyframe, flow_mean, flow_median, flow_mode, matches, inliers, scale_ratio, "
          "flow_statistic) SELECT id, kind, from_keyframe, to_keyframe, "
          "CASE WHEN flow_mean = flow_mode OR flow_mean = flow_median THEN NULL ELSE flow_mean END, flow_median, flow_mode, matches, "
          "inliers, scale_ratio, CASE WHEN flow_mean = flow_mode THEN 'mode' WHEN flow_mean = flow_median THEN 'median' ELSE 'mean' END "
          "FROM edges");
  db.exec("DROP TABLE edges");
  db.exec("ALTER TABLE edges_2 RENAME TO edges");
  db.exec("CREATE INDEX edges_by_from ON edges (from_keyframe)");
  db.exec("CREATE INDEX edges_by_to ON edges (to_keyframe)");
}

const std::vector<Migration>& migrations(FileKind kind) {
  static const std::vector<Migration> session_steps;
  static const std::vector<Migration> map_steps{migrateMap1To2};
  return kind == FileKind::Session ? session_steps : map_steps;
}

struct SqliteHeader {
  std::uint32_t page_size = 0;
  std::uint32_t page_count = 0;
  bool page_count_valid = false;
};

std::uint32_t bigEndian(const unsigned char* p, int bytes) {
  std::uint32_t value = 0;
  for (int i = 0; i < bytes; ++i) value = (value << 8) | p[i];
  return value;
}

// Reads the 100-byte SQLite header and refuses what is obviously not a complete database.
SqliteHeader readHeader(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw MapFormatError(ErrorKind::NotFound, path, "no such file", "check the path");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw MapFormatError(ErrorKind::NotFound, path, "is a folder, not a file", "give the path of the file inside it");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw MapFormatError(ErrorKind::Io, path, "cannot read the file size: " + ec.message());
  if (size == 0) {
    throw MapFormatError(ErrorKind::EmptyFile, path, "the file is empty (0 bytes)",
                         "it was never written; record or build it again");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapFormatError(ErrorKind::Io, path, "cannot open for reading", "check the file permissions");
  std::array<unsigned char, 100> header{};
  in.read(reinterpret_cast<char*>(header.data()), header.size());
  const auto got = static_cast<std::size_t>(in.gcount());
  static constexpr char kMagic[] = "SQLite format 3";  // 16 bytes with its NUL
  const bool magic = got >= 16 && std::equal(kMagic, kMagic + 16, header.begin());
  if (!magic) {
    throw MapFormatError(ErrorKind::NotSqlite, path, "not an SQLite database (no SQLite header)",
                         "give an ffi-vtr session (.ffisession) or map (.ffimap) file");
  }
  if (got < header.size()) {
    throw MapFormatError(ErrorKind::Truncated, path,
                         "truncated: only " + std::to_string(size) + " bytes, less than an SQLite header",
                         "restore the file from a copy");
  }
  SqliteHeader h;
  h.page_size = bigEndian(&header[16], 2);
  if (h.page_size == 1) h.page_size = 65536;
  h.page_count = bigEndian(&header[28], 4);
  h.page_count_valid = bigEndian(&header[24], 4) == bigEndian(&header[92], 4) && h.page_count > 0;
  if (h.page_count_valid && static_cast<std::uintmax_t>(h.page_size) * h.page_count > size) {
    throw MapFormatError(ErrorKind::Truncated, path,
                         "truncated: the header says " + std::to_string(std::uintmax_t{h.page_size} * h.page_count) +
                             " bytes but the file has " + std::to_string(size),
                         "the copy or download was cut short; restore the file from a complete copy");
  }
  return h;
}

FileKind otherKind(FileKind kind) { return kind == FileKind::Session ? FileKind::Map : FileKind::Session; }

std::string kindRemedy(FileKind actual) {
  return actual == FileKind::Map ? "this is a map: give it to ffi-repeat --map or ffi-map inspect"
                                 : "this is a raw session: turn it into a map with `ffi-map build`";
}

// Decides what the open database is; throws for anything but `expected` at a readable version.
int verifyIdentity(Database& db, FileKind expected) {
  const std::int64_t app = db.applicationId();
  const SchemaSpec& wanted = schemaFor(expected);
  const SchemaSpec& other = schemaFor(otherKind(expected));
  if (app == other.application_id) {
    throw MapFormatError(ErrorKind::WrongKind, db.path(),
                         std::string("is an ffi-vtr ") + toString(other.kind) + ", not a " + toString(expected),
                         kindRemedy(other.kind));
  }
  if (app != wanted.application_id) {
    throw MapFormatError(ErrorKind::ForeignFile, db.path(),
                         "an SQLite database, but not an ffi-vtr file (application_id " + std::to_string(app) + ")",
                         std::string("give an ffi-vtr ") + toString(expected) + " file");
  }
  const int version = db.userVersion();
  if (version > wanted.version) {
    throw MapFormatError(ErrorKind::NewerVersion, db.path(),
                         std::string("written with ") + toString(expected) + " schema version " +
                             std::to_string(version) + ", newer than version " + std::to_string(wanted.version) +
                             " that this build reads",
                         "upgrade ffi-vtr to a release that reads it");
  }
  if (version < 1) {
    throw MapFormatError(ErrorKind::Corrupt, db.path(), "schema version is 0: the file was never fully created",
                         "record or build it again");
  }
  return version;
}

void verifyTables(Database& db, const SchemaSpec& schema) {
  for (const TableSpec& table : schema.tables) {
    if (!db.hasTable(table.name)) {
      throw MapFormatError(ErrorKind::MissingTable, db.path(), std::string("table '") + table.name + "' is missing",
                           "the file is incomplete or was edited by hand; restore it from a copy");
    }
    const auto present = db.columns(table.name);
    for (const ColumnSpec& column : table.columns) {
      if (std::find(present.begin(), present.end(), column.name) == present.end()) {
        throw MapFormatError(ErrorKind::MissingTable, db.path(),
                             std::string("column '") + table.name + "." + column.name + "' is missing",
                             "the file is incomplete or was edited by hand; restore it from a copy");
      }
    }
  }
}

}  // namespace

const SchemaSpec& sessionSchema() {
  static const SchemaSpec schema = makeSessionSchema();
  return schema;
}

const SchemaSpec& mapSchema() {
  static const SchemaSpec schema = makeMapSchema();
  return schema;
}

const SchemaSpec& schemaFor(FileKind kind) { return kind == FileKind::Session ? sessionSchema() : mapSchema(); }

void createSchema(Database& db, const SchemaSpec& schema) {
  for (const TableSpec& table : schema.tables) db.exec(createTableSql(table));
  for (const char* index : schema.indices) db.exec(index);
  db.exec("PRAGMA application_id = " + std::to_string(schema.application_id));
  db.exec("PRAGMA user_version = " + std::to_string(schema.version));
}

Database openVerified(const std::filesystem::path& path, FileKind kind, OpenMode mode) {
  readHeader(path);
  Database db(path, mode == OpenMode::Create ? OpenMode::ReadWrite : mode);
  int version = verifyIdentity(db, kind);
  const SchemaSpec& schema = schemaFor(kind);
  if (version < schema.version) {
    if (mode == OpenMode::ReadOnly) {
      throw MapFormatError(ErrorKind::OlderVersion, path,
                           std::string("written with ") + toString(kind) + " schema version " + std::to_string(version) +
                               ", older than version " + std::to_string(schema.version) + " that this build reads",
                           "migrate it in place with `ffi-map upgrade " + path.string() +
                               "` (keep a copy if an older ffi-vtr must still read it)");
    }
    const auto& steps = migrations(kind);
    Transaction tx(db);
    for (; version < schema.version; ++version) {
      steps.at(static_cast<std::size_t>(version - 1))(db);
      db.exec("UPDATE meta SET value = '" + std::to_string(version + 1) + "' WHERE key = 'schema_version'");
      db.exec("PRAGMA user_version = " + std::to_string(version + 1));
    }
    tx.commit();
  }
  verifyTables(db, schema);
  db.exec("PRAGMA foreign_keys = ON");
  return db;
}

}  // namespace ffi::mapformat::detail

namespace ffi::mapformat {

const char* toString(FileKind kind) { return kind == FileKind::Session ? "session" : "map"; }

FileProbe probeFile(const std::filesystem::path& path) {
  detail::readHeader(path);
  detail::Database db(path, detail::OpenMode::ReadOnly);
  const std::int64_t app = db.applicationId();
  FileKind kind = FileKind::Session;
  if (app == detail::mapSchema().application_id) {
    kind = FileKind::Map;
  } else if (app != detail::sessionSchema().application_id) {
    throw MapFormatError(ErrorKind::ForeignFile, path,
                         "an SQLite database, but not an ffi-vtr file (application_id " + std::to_string(app) + ")",
                         "give an ffi-vtr session (.ffisession) or map (.ffimap) file");
  }
  return FileProbe{kind, detail::verifyIdentity(db, kind)};
}

}  // namespace ffi::mapformat
