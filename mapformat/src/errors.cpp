#include "ffi/mapformat/errors.hpp"

namespace ffi::mapformat {

std::string_view toString(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::NotFound: return "not found";
    case ErrorKind::EmptyFile: return "empty file";
    case ErrorKind::NotSqlite: return "not an SQLite database";
    case ErrorKind::Truncated: return "truncated";
    case ErrorKind::Corrupt: return "corrupt";
    case ErrorKind::ForeignFile: return "foreign file";
    case ErrorKind::WrongKind: return "wrong kind of file";
    case ErrorKind::NewerVersion: return "newer schema version";
    case ErrorKind::OlderVersion: return "older schema version";
    case ErrorKind::MissingTable: return "missing table or column";
    case ErrorKind::BadBlob: return "bad blob";
    case ErrorKind::BadValue: return "bad value";
    case ErrorKind::NotFoundRecord: return "no such record";
    case ErrorKind::InvalidArgument: return "invalid argument";
    case ErrorKind::Io: return "I/O error";
  }
  return "unknown";
}

namespace {
std::string compose(const std::filesystem::path& file, const std::string& problem, const std::string& remedy) {
  std::string text = file.string() + ": " + problem;
  if (!remedy.empty()) text += " (" + remedy + ")";
  return text;
}
}  // namespace

MapFormatError::MapFormatError(ErrorKind kind, std::filesystem::path file, const std::string& problem,
                               const std::string& remedy)
    : std::runtime_error(compose(file, problem, remedy)), kind_(kind), file_(std::move(file)) {}

}  // namespace ffi::mapformat
