#pragma once
// A real ROS master for the tests: Debian's rosmaster on a free loopback port, with its logs in a
// scratch folder; ROS_MASTER_URI and ROS_IP point this process at it (nothing else on the machine is
// contacted). Stopped (SIGTERM, then SIGKILL) at the end.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

extern char** environ;

namespace ffi::test {

inline int freeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("no free port");
  socklen_t n = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

inline bool portOpen(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

class RosMaster {
 public:
  explicit RosMaster(const std::filesystem::path& home) : port_(freeLoopbackPort()) {
    std::filesystem::create_directories(home);
    const std::string uri = "http://127.0.0.1:" + std::to_string(port_);
    ::setenv("ROS_MASTER_URI", uri.c_str(), 1);
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::unsetenv("ROS_HOSTNAME");
    ::setenv("ROS_HOME", home.c_str(), 1);
    ::setenv("ROS_LOG_DIR", (home / "log").c_str(), 1);
    const std::string port = std::to_string(port_);
    const char* argv[] = {FFI_ROSMASTER, "--core", "-p", port.c_str(), nullptr};
    if (::posix_spawn(&pid_, FFI_ROSMASTER, nullptr, nullptr, const_cast<char**>(argv), environ) != 0) {
      throw std::runtime_error(std::string("cannot start ") + FFI_ROSMASTER);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!portOpen(port_)) {
      if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("rosmaster did not open port " + port);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  ~RosMaster() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 50; ++i) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  RosMaster(const RosMaster&) = delete;
  RosMaster& operator=(const RosMaster&) = delete;
  int port() const { return port_; }

 private:
  int port_;
  pid_t pid_ = 0;
};

}  // namespace ffi::test
