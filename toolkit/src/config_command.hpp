#pragma once
#include <CLI/CLI.hpp>

namespace ffi::toolkit {
// ffi-map config [--config FILE]: print the effective configuration (defaults, overridden by FILE).
void addConfigCommand(CLI::App& app);
}
