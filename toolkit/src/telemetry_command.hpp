#pragma once
#include <CLI/CLI.hpp>

namespace ffi::toolkit {
// ffi-map telemetry RUN: summarise ffi-repeat telemetry and plot it (tracked keyframe, direction,
// inliers over time).
void addTelemetryCommand(CLI::App& app);
}
