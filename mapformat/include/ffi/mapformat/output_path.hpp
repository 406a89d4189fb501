#pragma once
// An output must never replace one of its own inputs: `ffi-map build S -o S --force` replaced the
// recording with the map built from it, `report M -o M` the map with its HTML page.

#include <filesystem>

namespace ffi::mapformat {

// True when `a` and `b` name the same file: the same path after resolving `.`, `..` and symbolic links,
// or two names (hard links) of one existing file. False when they differ or neither exists.
bool sameFile(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace ffi::mapformat
