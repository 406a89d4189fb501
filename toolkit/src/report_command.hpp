#pragma once
#include <CLI/CLI.hpp>

namespace ffi::toolkit {
// ffi-map report MAP -o report.html: one self-contained page with summary, plots, thumbnails, warnings.
void addReportCommand(CLI::App& app);
}
