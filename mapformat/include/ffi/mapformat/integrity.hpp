#pragma once
// A full check of a session or map file: what `ffi-map check` reports. Unlike opening, this reads every
// page and every row, so it finds damage that opening (which reads only the meta table) cannot see.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ffi/mapformat/errors.hpp"
#include "ffi/mapformat/file_kind.hpp"

namespace ffi::mapformat {

struct IntegrityProblem {
  std::string check;    // "open", "sqlite", "foreign_keys", "blob_size", "value", "reference", "read" (what a reader refuses)
  std::string message;  // what is wrong and where (table, row)
};

struct IntegrityReport {
  std::filesystem::path file;
  std::optional<FileKind> kind;  // empty when the file could not be identified
  int schema_version = 0;
  std::vector<IntegrityProblem> problems;
  bool ok() const { return problems.empty(); }
};

// Never throws for a bad file: every finding, including "cannot be opened", is a problem in the report.
IntegrityReport checkIntegrity(const std::filesystem::path& path);

}  // namespace ffi::mapformat
