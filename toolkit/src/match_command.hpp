#pragma once
#include <CLI/CLI.hpp>

namespace ffi::toolkit {
// ffi-map match REF QUERY | --pairs FILE: feature flow f(QUERY|REF) between images.
void addMatchCommand(CLI::App& app);
}
