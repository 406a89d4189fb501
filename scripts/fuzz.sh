#!/usr/bin/env bash
# Fuzzes every file format the system reads with clang's libFuzzer (issue 14; docs/reliability.md):
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]        (default: 600 s, every target)
# Builds the fuzz targets with clang, AddressSanitizer and UndefinedBehaviorSanitizer into
# $FFI_FUZZ_BUILD_DIR (default ./build-fuzz), runs each for SECONDS on a working corpus seeded from
# tests/fuzz/corpus/<target>/ (and the seeds CTest replays), and prints one line per target: runs,
# new corpus entries, crashes. A crash, leak or hang stops that target and leaves the input in
# build-fuzz/artifacts/<target>/: add it to tests/fuzz/corpus/<target>/ once fixed, so the replay test keeps it.
# Exit 0 when no target failed. The normal build replays the corpora as tests (Fuzz.*CorpusReplays).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FFI_FUZZ_BUILD_DIR:-$root/build-fuzz}
seconds=${1:-600}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(world_file config_yaml store_file map_rows telemetry_jsonl carmen_log pairs_file onnx_model bag_import)
fi
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found: apt-get install clang libclang-rt-14-dev" >&2; exit 2; }

flags="-fsanitize=address,undefined -fsanitize=fuzzer-no-link -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g -O1"
mkdir -p "$build"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFFI_FUZZ=ON -DFFI_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; exit 2; }
available=()
known=$(cmake --build "$build" --target help)  # captured first: grep -q closing the pipe early fails under pipefail
for t in "${targets[@]}"; do
  if grep -q "fuzz_$t\$" <<<"$known"; then available+=("$t"); else echo "fuzz.sh: no target $t in this build (bag_import needs ROS)"; fi
done
[ ${#available[@]} -gt 0 ] || { echo "fuzz.sh: none of the targets is in this build" >&2; exit 2; }
cmake --build "$build" -j2 --target $(printf 'fuzz_%s ' "${available[@]}")

seeds_of() {
  case "$1" in
    world_file) echo "$root/samples/worlds" ;;
    store_file) echo "$root/tests/data/schema1_orb.ffimap" ;;
  esac
}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/sanitizer/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=0
printf '%-16s %8s %10s %8s %s\n' target seconds runs corpus result
for t in "${available[@]}"; do
  work="$build/corpus/$t" artifacts="$build/artifacts/$t/"
  mkdir -p "$work" "$artifacts" "$build/logs"
  # libFuzzer takes corpus folders only: seed files are copied into the working corpus.
  seed_dirs=()
  for seed in $(seeds_of "$t"); do
    if [ -d "$seed" ]; then seed_dirs+=("$seed"); else cp -n "$seed" "$work/"; fi
  done
  log="$build/logs/$t.log"
  set +e
  (cd "$build" && "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 -max_len=262144 \
    -print_final_stats=1 -artifact_prefix="$artifacts" "$work" "$root/tests/fuzz/corpus/$t" "${seed_dirs[@]}") >"$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  entries=$(find "$work" -type f | wc -l)
  if [ $rc -eq 0 ]; then result=ok; else result="FAILED (exit $rc, see $log)"; failed=1; fi
  printf '%-16s %8s %10s %8s %s\n' "$t" "$seconds" "$runs" "$entries" "$result"
done
exit $failed
