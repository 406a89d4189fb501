#pragma once
#include <CLI/CLI.hpp>

namespace ffi::toolkit {
// ffi-map diff A B [--json]: exit 0 same, 1 different, 2 error.
void addDiffCommand(CLI::App& app);
}
