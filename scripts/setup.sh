#!/usr/bin/env bash
# Installs every Debian 12 package rb5 needs to build, test and run. Idempotent: packages that
# are already installed are not touched, and nothing is downloaded when all are there.
set -euo pipefail

PACKAGES=(
  # toolchain
  cmake g++ make pkg-config clang libclang-rt-14-dev
  # libraries
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libboost-dev libssl-dev libpng-dev libcairo2-dev liblzf-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev socat
  # Teensy 4.0 (Cortex-M7) cross build of the firmware core
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-dev
  # the base station's browser test (headless Chromium; docs/station.md)
  chromium
  # ROS 1 adapter (src/ros, docs/ros.md): roscpp, tf2, the messages, and for its tests the ROS
  # master and rosbag
  libroscpp-dev libtf2-ros-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
  libvisualization-msgs-dev libdiagnostic-msgs-dev libstd-srvs-dev libros-rosgraph-msgs-dev
  python3-rosmaster python3-rosbag
)
# Node.js and npm for the station page's npm packages; a Node.js that brings its own npm (e.g.
# NodeSource's) is kept: Debian's npm package would conflict with it.
command -v node >/dev/null 2>&1 || PACKAGES+=(nodejs)
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
else
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The station page's npm packages (web/package-lock.json: nipplejs, playwright-core) into the
# default build tree; only when the lockfile changed. Other build trees get them from the CMake
# build (web/CMakeLists.txt), the same `npm ci`.
root="$(cd "$(dirname "$0")/.." && pwd)"
stamp="$root/build/web/node_modules/.package-lock.json"
if [ ! -f "$stamp" ] || [ "$root/web/package-lock.json" -nt "$stamp" ]; then
  mkdir -p "$root/build/web"
  cp "$root/web/package.json" "$root/web/package-lock.json" "$root/build/web/"
  (cd "$root/build/web" && npm ci --no-audit --no-fund --loglevel=error)
fi
