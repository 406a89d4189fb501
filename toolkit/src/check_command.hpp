#pragma once
#include <CLI/CLI.hpp>

namespace ffi::toolkit {
// ffi-map check FILE: integrity, schema, references, blob sizes, NaN. Exit 0 ok, 1 problems, 2 error.
void addCheckCommand(CLI::App& app);
}
