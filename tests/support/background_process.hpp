#pragma once
// A command line run in the background (through /bin/sh, output to a log file), for tests that need
// several programs at once (a ROS master, a simulator bridge, a recorder). Stopped with SIGTERM, then
// SIGKILL, when it goes out of scope.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

extern char** environ;

namespace ffi::test {

class BackgroundProcess {
 public:
  BackgroundProcess(const std::string& command, const std::filesystem::path& log) {
    const std::string line = "exec " + command + " >" + log.string() + " 2>&1";
    const char* argv[] = {"/bin/sh", "-c", line.c_str(), nullptr};
    if (::posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) {
      throw std::runtime_error("cannot start: " + command);
    }
  }
  ~BackgroundProcess() {
    if (exit_code_ || pid_ <= 0) return;
    signal(SIGTERM);
    if (!waitFor(std::chrono::seconds(5))) {
      signal(SIGKILL);
      waitFor(std::chrono::seconds(5));
    }
  }
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;

  void signal(int sig) const {
    if (!exit_code_) ::kill(pid_, sig);
  }
  // The exit code (128 + signal when killed) once it has ended within `timeout`; empty: still running.
  std::optional<int> waitFor(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!exit_code_) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      if (std::chrono::steady_clock::now() > deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return exit_code_;
  }

 private:
  pid_t pid_ = 0;
  std::optional<int> exit_code_;
};

}  // namespace ffi::test
