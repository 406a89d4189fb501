#pragma once
// What every ffi-map subcommand shares: exit codes, error reporting, loading the vision configuration.

#include <CLI/CLI.hpp>

#include <string>

#include "ffi/vision/vision_config.hpp"

namespace ffi::toolkit {

// Exit codes of ffi-map: 0 success (or "same" for diff, "ok" for check), 1 a negative verdict
// ("different", "problems found"), 2 an error (bad input, missing file, bad configuration).
inline constexpr int kExitOk = 0;
inline constexpr int kExitVerdict = 1;
inline constexpr int kExitError = 2;

// Thrown by a command to end ffi-map with `code` after printing `message` to stderr.
class CommandFailure : public std::runtime_error {
 public:
  CommandFailure(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

// The options every vision-using command takes, and the VisionConfig they produce.
struct VisionOptions {
  std::string config_file;  // YAML with a `vision:` section
  std::string features;     // "", "auto", "xfeat" or "orb": overrides vision.backend
  std::string model;        // overrides vision.xfeat.model_path
  void add(CLI::App& command);
  vision::VisionConfig load() const;  // throws CommandFailure(kExitError) on a bad configuration
};

}  // namespace ffi::toolkit
