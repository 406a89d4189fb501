#pragma once
// SHA-256 of a file, as lowercase hex: maps record which model file made their features.

#include <filesystem>
#include <string>

namespace ffi::vision {

std::string sha256File(const std::filesystem::path& path);  // throws VisionError when unreadable
std::string sha256Hex(const void* data, std::size_t size);

}  // namespace ffi::vision
