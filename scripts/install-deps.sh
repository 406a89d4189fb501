#!/usr/bin/env bash
# Installs the Debian 12 packages that building and testing ffi-vtr need.
# Idempotent: packages already present are left alone; `apt-get update` runs at most once,
# and only when something is missing. Nothing comes from outside Debian's archive.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libopencv-dev          # images, features, RANSAC, DNN (XFeat on ONNX)
  libdnnl-dev            # oneDNN: XFeat's convolutions 2 to 4 times faster than OpenCV's DNN (optional at build time)
  libeigen3-dev          # linear algebra
  libsqlite3-dev sqlite3 # session and map stores; sqlite3 CLI for inspection and tests
  libpcl-dev             # LiDAR point-cloud filtering
  libgtest-dev libgmock-dev
  libbenchmark-dev
  libcli11-dev           # command lines
  libyaml-cpp-dev        # configuration files
  nlohmann-json3-dev     # --json output, telemetry
  libspdlog-dev libfmt-dev
  chromium               # headless browser: the test that renders ffi-map's HTML report
  # ROS 1 (Debian's own packages; ROS 2 is not in Debian 12): the bridge, ffi-map import-bag, and the
  # tests that start a real rosmaster. The project builds without them (cmake -DFFI_WITH_ROS=OFF).
  ros-core python3-rosbag catkin
  libroscpp-dev librosbag-storage-dev libros-rosgraph-msgs-dev
  libstd-msgs-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev libdiagnostic-msgs-dev
  python3-nav-msgs python3-diagnostic-msgs python3-sensor-msgs python3-geometry-msgs  # rostopic echo of them
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
