#!/usr/bin/env bash
# Installs the Debian packages, configures, builds (2 jobs) and runs the whole test suite.
# This is the README's test command; .ci/run calls it unchanged.
#   FFI_BUILD_DIR   build folder            (default: ./build)
#   FFI_SHARED_DIR  shared models/datasets  (default: ../shared next to the checkout)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FFI_BUILD_DIR:-$root/build}
shared=${FFI_SHARED_DIR:-$root/../shared}

bash "$root/scripts/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFFI_WARNINGS_AS_ERRORS=ON -DFFI_SHARED_DIR="$shared"
cmake --build "$build" -j2
ctest --test-dir "$build" -j2 --output-on-failure
