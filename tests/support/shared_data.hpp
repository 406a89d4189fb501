#pragma once
// Where the shared models and datasets are: $FFI_SHARED_DIR, else the folder CMake was configured with.

#include <cstdlib>
#include <filesystem>

namespace ffi::test {

inline std::filesystem::path sharedDir() {
  if (const char* env = std::getenv("FFI_SHARED_DIR"); env && *env) return env;
  return FFI_SHARED_DIR_DEFAULT;
}

inline std::filesystem::path xfeatModelPath() { return sharedDir() / "models" / "xfeat_480x640.onnx"; }
inline bool haveXFeatModel() { return std::filesystem::is_regular_file(xfeatModelPath()); }

}  // namespace ffi::test
