#pragma once
#include <CLI/CLI.hpp>

namespace ffi::toolkit {
// ffi-map build SESSION... -o MAP [--config FILE]
void addBuildCommand(CLI::App& app);
}
