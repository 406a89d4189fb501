#!/usr/bin/env bash
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer (issue 14; docs/reliability.md):
#   scripts/sanitize.sh [CTEST_ARGS...]
# Builds into $FFI_SANITIZE_BUILD_DIR (default ./build-sanitize) with g++ -fsanitize=address,undefined,
# then runs every test except the long closed-loop routes, plus one short closed-loop route (the camera
# that stops, on the office route). Any ASan report, leak (third-party leaks in tests/sanitizer/lsan.supp)
# or UBSan finding fails its test. Extra arguments go to ctest (e.g. -R MapStore).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FFI_SANITIZE_BUILD_DIR:-$root/build-sanitize}
shared=${FFI_SHARED_DIR:-$root/../shared}
# Eigen switches to its own aligned allocator under AddressSanitizer, while Debian's PCL (not
# instrumented, baseline x86-64) allocates with plain malloc: an Eigen-holding PCL object made in PCL and
# freed in our code would then be freed the wrong way. So this build is baseline x86-64 throughout (no
# AVX: 16-byte alignment, which glibc's malloc gives) and tells Eigen that malloc is aligned, as it is
# in the normal build.
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g -O1 -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFFI_SHARED_DIR="$shared" -DFFI_BUILD_BENCHMARKS=OFF -DFFI_NATIVE_ARCH=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined"
cmake --build "$build" -j2
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:allocator_may_return_null=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/sanitizer/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# The install-consumer test builds a separate project against the installed (instrumented) libraries:
# it needs the same flags (CMake reads these when it configures that project).
export CXXFLAGS="-fsanitize=address,undefined" LDFLAGS="-fsanitize=address,undefined"
status=0
ctest --test-dir "$build" -j2 --output-on-failure -E 'ClosedLoop|RosClosedLoop|BenchSmoke|OpenCvCamera' "$@" || status=1
if [ $# -eq 0 ]; then
  # OpenCV's videoio probes USB cameras through libdc1394 and libusb, which keep their device lists; the
  # fast unwinder stops inside libusb (no frame pointers) before the OpenCV frame that lsan.supp names,
  # so these tests unwind fully.
  ASAN_OPTIONS="$ASAN_OPTIONS:fast_unwind_on_malloc=0" ctest --test-dir "$build" --output-on-failure -R 'OpenCvCamera' || status=1
  ctest --test-dir "$build" --output-on-failure -R 'ClosedLoop.CameraThatStopsStopsTheRobotWithinAControlCycle' || status=1
fi
exit $status
