#pragma once
// What the fuzz targets share: the input as a file (every loader under test reads files), in a folder
// of this process's own that is removed at exit.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace ffi::fuzz {

inline const std::filesystem::path& scratchDir() {
  struct Dir {
    std::filesystem::path path;
    Dir() : path(std::filesystem::temp_directory_path() / ("ffi-fuzz-" + std::to_string(::getpid()))) { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

// Writes the input to scratchDir()/name (replacing it) and returns the path; SQLite's side files of an
// earlier input are removed with it.
inline std::filesystem::path inputFile(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const auto file = scratchDir() / name;
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(file.string() + suffix, ec);
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

inline std::string inputText(const std::uint8_t* data, std::size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

}  // namespace ffi::fuzz
