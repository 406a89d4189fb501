#pragma once
// Expensive fixtures (sessions recorded in the simulator, maps built from them) made once per build
// folder and shared by the test processes CTest starts: the first process builds it under a lock,
// the others wait and reuse it.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

namespace ffi::test {

inline std::filesystem::path sharedFixture(const std::string& name, const std::function<void(const std::filesystem::path&)>& make) {
  const std::filesystem::path root = std::filesystem::path(FFI_TEST_FIXTURE_DIR);
  std::filesystem::create_directories(root);
  const auto dir = root / name;
  const auto lock_path = root / (name + ".lock");
  const int fd = ::open(lock_path.c_str(), O_CREAT | O_RDWR, 0644);
  ::flock(fd, LOCK_EX);
  if (!std::filesystem::exists(dir / "complete")) {
    std::filesystem::remove_all(dir);
    const auto partial = root / (name + ".partial");
    std::filesystem::remove_all(partial);
    std::filesystem::create_directories(partial);
    try {
      make(partial);
    } catch (...) {
      ::flock(fd, LOCK_UN);
      ::close(fd);
      throw;
    }
    // A GoogleTest ASSERT inside `make` only returns from it: such a fixture is not complete.
    if (::testing::Test::HasFatalFailure()) {
      ::flock(fd, LOCK_UN);
      ::close(fd);
      throw std::runtime_error("fixture " + name + " failed to build (see the failures above); nothing kept");
    }
    std::ofstream(partial / "complete") << "ok\n";
    std::filesystem::rename(partial, dir);
  }
  ::flock(fd, LOCK_UN);
  ::close(fd);
  return dir;
}

}  // namespace ffi::test
