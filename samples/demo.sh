#!/usr/bin/env bash
# The README's main command: the whole teach-and-repeat job in the simulator's default world.
#   ffi-teach (the scripted operator drives the taught route) -> ffi-map build -> ffi-map report
#   -> ffi-repeat (closed loop, the loop's compute time charged to simulated time) -> ffi-map telemetry
#   (summary, pictures), then the end-point distance.
# Settings (environment):
#   FFI_DEMO_DIR       output folder         (default: ./demo-output)
#   FFI_DEMO_WORLD     simulator world       (default: samples/worlds/office.yaml)
#   FFI_DEMO_SCENARIO  scenario to repeat in (default: static; teaching is always static)
#   FFI_BUILD_DIR      build folder          (default: ./build)
#   FFI_SHARED_DIR     shared models         (default: ../shared; without the XFeat model, ORB is used)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FFI_BUILD_DIR:-$root/build}
out=${FFI_DEMO_DIR:-$root/demo-output}
world=${FFI_DEMO_WORLD:-$root/samples/worlds/office.yaml}
scenario=${FFI_DEMO_SCENARIO:-static}
export FFI_SHARED_DIR=${FFI_SHARED_DIR:-$root/../shared}

bash "$root/scripts/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFFI_SHARED_DIR="$FFI_SHARED_DIR" > /dev/null
cmake --build "$build" -j2 --target ffi-teach ffi-map ffi-repeat
teach="$build/runtime/teach/ffi-teach"
ffi_map="$build/toolkit/ffi-map"
repeat="$build/runtime/repeat/ffi-repeat"

mkdir -p "$out"
echo "== 1. teach: the scripted operator drives the route of $(basename "$world") (camera at 10 Hz)"
"$teach" --world "$world" --scenario static --camera-rate 10 -o "$out/teach.ffisession" --force
echo "== 2. ffi-map build"
"$ffi_map" build "$out/teach.ffisession" -o "$out/route.ffimap" --force --features auto
echo "== 3. ffi-map report"
"$ffi_map" report "$out/route.ffimap" -o "$out/map-report.html"
echo "== 4. ffi-repeat: closed loop in the simulator, scenario '$scenario'"
status=0
"$repeat" --map "$out/route.ffimap" --world "$world" --scenario "$scenario" -o "$out/repeat" || status=$?
echo "== 5. ffi-map telemetry"
"$ffi_map" telemetry "$out/repeat" -o "$out/repeat/telemetry.png" --trajectory "$out/repeat/trajectory.png" --map "$out/route.ffimap"

value() { sed -n "s/^ *\"$1\": \"\{0,1\}\([^\",]*\)\"\{0,1\},\{0,1\}$/\1/p" "$out/repeat/summary.json"; }
echo
echo "results in $out:"
echo "  route.ffimap                 the map (ffi-map inspect, check, diff, edit work on it)"
echo "  map-report.html              the map report: summary, warnings, flow and inlier plots, keyframes"
echo "  repeat/trajectory.png        from above: the taught keyframes (blue) and the repeated path (red), ground truth"
echo "  repeat/telemetry.png         tracked keyframe, direction and inliers over time"
echo "  repeat/telemetry.jsonl       one record per control cycle (docs/telemetry.md); repeat/summary.json, repeat/repeat.log,"
echo "  repeat/config.yaml           the configuration that ran"
echo
echo "repeat $(value status) after $(value frames) frames ($(value frames_dropped) dropped while the loop was busy); end-point distance $(printf '%.3f' "$(value end_point_distance_m)") m," \
     "collisions $(value collisions)"
exit "$status"
