#pragma once
// A one-line progress bar on stderr, redrawn at most ten times a second; silent when stderr is not a
// terminal (logs and CI get the final summary only).

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace ffi::toolkit {

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled = isatty(STDERR_FILENO) != 0) : enabled_(enabled) {}
  ~ProgressBar() { done(); }

  void update(const std::string& label, int done_count, int total, const std::string& detail) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done_count < total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    constexpr int kWidth = 30;
    const int filled = total > 0 ? kWidth * done_count / total : 0;
    std::fprintf(stderr, "\r%s [%s%s] %d/%d %s   ", label.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), done_count, total, detail.c_str());
    std::fflush(stderr);
    drawn_ = true;
  }

  void done() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace ffi::toolkit
