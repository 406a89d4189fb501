#pragma once
#include <CLI/CLI.hpp>

namespace ffi::toolkit {
// ffi-map upgrade FILE: migrates a map or session of an older schema version to this build's, in place.
void addUpgradeCommand(CLI::App& app);
}
