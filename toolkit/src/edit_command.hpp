#pragma once
#include <CLI/CLI.hpp>

namespace ffi::toolkit {
// ffi-map edit MAP prune|split|merge|trim|rename ...   and   ffi-map stitch MAP --route NAME SEGMENT...
void addEditCommand(CLI::App& app);
void addStitchCommand(CLI::App& app);
}
