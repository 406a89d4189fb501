#pragma once
#include <CLI/CLI.hpp>

namespace ffi::toolkit {
// ffi-map import-bag BAG -o OUT.ffisession --image-topic T --odom-topic T [...]: a ROS 1 bag becomes a
// teach session. Without ROS 1 at build time the command exists and says how to get it.
void addImportBagCommand(CLI::App& app);
}
