#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, then runs the furthest pipeline on main:
#   generated session -> ffi-map build -> ffi-map inspect -> ffi-map check -> ffi-map match (picture)
# and prints where the results are.
#   FFI_DEMO_DIR    output folder    (default: ./demo-output)
#   FFI_BUILD_DIR   build folder     (default: ./build)
#   FFI_SHARED_DIR  shared models    (default: ../shared; without the XFeat model, ORB is used)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FFI_BUILD_DIR:-$root/build}
out=${FFI_DEMO_DIR:-$root/demo-output}
export FFI_SHARED_DIR=${FFI_SHARED_DIR:-$root/../shared}

bash "$root/scripts/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFFI_SHARED_DIR="$FFI_SHARED_DIR" > /dev/null
cmake --build "$build" -j2 --target ffi-map ffi-sample-session
ffi_map="$build/toolkit/ffi-map"

mkdir -p "$out"
echo "== 1. teach: writing a session of generated images"
"$build/samples/ffi-sample-session" --frames 150 -o "$out/teach.ffisession" --force
echo "== 2. ffi-map build"
"$ffi_map" build "$out/teach.ffisession" -o "$out/route.ffimap" --force --features auto
echo "== 3. ffi-map inspect"
"$ffi_map" inspect "$out/route.ffimap"
"$ffi_map" inspect "$out/route.ffimap" --json --keyframes > "$out/route.json"
echo "== 4. ffi-map check"
"$ffi_map" check "$out/route.ffimap"
echo "== 5. ffi-map match: first keyframe against a frame in the turn"
sqlite3 "$out/route.ffimap" "SELECT writefile('$out/keyframe-0.png', data) FROM keyframe_images ORDER BY keyframe_id LIMIT 1" > /dev/null
sqlite3 "$out/route.ffimap" "SELECT writefile('$out/keyframe-3.png', data) FROM keyframe_images ORDER BY keyframe_id LIMIT 1 OFFSET 3" > /dev/null
"$ffi_map" match "$out/keyframe-0.png" "$out/keyframe-3.png" --draw "$out/match.png"
echo
echo "results in $out: route.ffimap (the map), route.json (ffi-map inspect --json), match.png (inlier matches)"
