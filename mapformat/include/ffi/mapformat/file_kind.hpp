#pragma once
// Telling our two file kinds apart, and refusing everything else with a useful message.

#include <filesystem>

namespace ffi::mapformat {

enum class FileKind { Session, Map };

// Schema version this build writes, and the newest it reads.
inline constexpr int kSessionSchemaVersion = 1;
inline constexpr int kMapSchemaVersion = 2;  // 2: int8 descriptors, edges.flow_mean the mean, edges.flow_statistic

// File name extensions the tools use (any name opens; the header decides what a file is).
inline constexpr const char* kSessionExtension = ".ffisession";
inline constexpr const char* kMapExtension = ".ffimap";

struct FileProbe {
  FileKind kind = FileKind::Session;
  int schema_version = 0;
};

// Checks that `path` is an ffi-vtr session or map this build can read, without opening it for writing.
// Throws MapFormatError (NotFound, EmptyFile, NotSqlite, Truncated, Corrupt, ForeignFile, NewerVersion).
FileProbe probeFile(const std::filesystem::path& path);

const char* toString(FileKind kind);

}  // namespace ffi::mapformat
