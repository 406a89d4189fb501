#pragma once
#include <CLI/CLI.hpp>

namespace ffi::toolkit {
// ffi-map inspect MAP [--keyframes] [--json]
void addInspectCommand(CLI::App& app);
}
