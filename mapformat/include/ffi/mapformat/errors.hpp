#pragma once
// Typed errors of the session and map stores. Every message names the file, the problem and, where there
// is one, what the user can do about it.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ffi::mapformat {

enum class ErrorKind {
  NotFound,        // the file does not exist
  EmptyFile,       // zero bytes
  NotSqlite,       // not an SQLite 3 database
  Truncated,       // shorter than its own header says
  Corrupt,         // SQLite reports a malformed database
  ForeignFile,     // an SQLite database, but not one of ours
  WrongKind,       // a map where a session was expected, or the other way round
  NewerVersion,    // written by a newer schema version than this build understands
  OlderVersion,    // an older schema version, opened read-only (`ffi-map upgrade` migrates it)
  MissingTable,    // a table or column of the schema is absent
  BadBlob,         // a blob whose size does not match its declared shape
  BadValue,        // NaN, infinity, NULL or a non-number where a number belongs
  NotFoundRecord,  // a keyframe, segment or route id/name that is not in the file
  InvalidArgument, // the caller passed a value the file must not hold (for example NaN)
  Io,              // any other SQLite or file-system failure
};

std::string_view toString(ErrorKind kind);

class MapFormatError : public std::runtime_error {
 public:
  MapFormatError(ErrorKind kind, std::filesystem::path file, const std::string& problem,
                 const std::string& remedy = {});

  ErrorKind kind() const { return kind_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  ErrorKind kind_;
  std::filesystem::path file_;
};

}  // namespace ffi::mapformat
