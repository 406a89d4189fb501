#pragma once
// The SQL schema of both file kinds, as data: used to create files, to verify opened files, and (through
// the tests) to check docs/map-format.md.

#include <string>
#include <vector>

#include "ffi/mapformat/file_kind.hpp"
#include "sqlite_database.hpp"

namespace ffi::mapformat::detail {

struct ColumnSpec {
  const char* name;
  const char* declaration;  // type and constraints
};

struct TableSpec {
  const char* name;
  std::vector<ColumnSpec> columns;
  const char* table_constraints = "";  // appended after the columns
};

struct SchemaSpec {
  FileKind kind;
  int version;
  std::int64_t application_id;
  std::vector<TableSpec> tables;
  std::vector<const char*> indices;  // full CREATE INDEX statements
};

const SchemaSpec& sessionSchema();
const SchemaSpec& mapSchema();
const SchemaSpec& schemaFor(FileKind kind);

// Creates every table and index, sets application_id and user_version. Call inside a transaction.
void createSchema(Database& db, const SchemaSpec& schema);

// Opens `path` as a file of `kind`: probes the header, refuses foreign, wrong-kind, newer and incomplete
// files, migrates older versions when `mode` allows writing, and turns on foreign keys.
Database openVerified(const std::filesystem::path& path, FileKind kind, OpenMode mode);

}  // namespace ffi::mapformat::detail
