#!/usr/bin/env bash
# Installs every Debian 12 package rb5 needs to build, test and run. Idempotent: packages that
# are already installed are not touched, and nothing is downloaded when all are there.
#   scripts/setup.sh                 the native packages (build, tests, ROS, the station's npm ones)
#   scripts/setup.sh aarch64         the aarch64 cross build's packages instead (Debian's
#                                    multiarch: the arm64 architecture, the :arm64 -dev packages,
#                                    the cross compiler, qemu-user)
#   scripts/setup.sh native aarch64  both in one apt-get run
# RB5_SETUP_DOWNLOAD_ONLY=1 fetches the missing packages into apt's cache without installing
# them: scripts/test.sh downloads the aarch64 ones (most of their install time on a slow mirror)
# while the other steps compile, and build-aarch64.sh's own setup.sh then installs from the cache.
set -euo pipefail

NATIVE_PACKAGES=(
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
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
native=0
aarch64=0
[ $# -eq 0 ] && native=1
for arg in "$@"; do
  case "$arg" in
    native) native=1 ;;
    aarch64) aarch64=1 ;;
    *) echo "setup.sh: unknown package set '$arg' (native, aarch64)" >&2; exit 2 ;;
  esac
done
PACKAGES=()
if [ "$native" = 1 ]; then
  PACKAGES+=("${NATIVE_PACKAGES[@]}")
  # Node.js and npm for the station page's npm packages; a Node.js that brings its own npm (e.g.
  # NodeSource's) is kept: Debian's npm package would conflict with it.
  command -v node >/dev/null 2>&1 || PACKAGES+=(nodejs)
  command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)
fi
if [ "$aarch64" = 1 ]; then
  # The static Jetson build (scripts/build-aarch64.sh). The header-only packages (Eigen,
  # nlohmann-json, CLI11, Boost) are arch-independent: the native ones serve. libyaml-cpp-dev is
  # not Multi-Arch: same in Debian 12, so build-aarch64.sh unpacks its arm64 .deb instead.
  PACKAGES+=(
    g++-aarch64-linux-gnu qemu-user pkg-config
    libspdlog-dev:arm64 libfmt-dev:arm64 libssl-dev:arm64 libpng-dev:arm64
    zlib1g-dev:arm64 liblzf-dev:arm64 libcairo2-dev:arm64 libgtest-dev:arm64 libgmock-dev:arm64
  )
  # A new architecture: the apt-get update below (the :arm64 packages are missing) fetches its lists.
  dpkg --print-foreign-architectures | grep -qx arm64 || $SUDO dpkg --add-architecture arm64
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
else
  $SUDO apt-get update -qq
  if [ "${RB5_SETUP_DOWNLOAD_ONLY:-0}" = 1 ]; then
    echo "setup: downloading ${missing[*]}"
    $SUDO apt-get install -y -qq --no-install-recommends --download-only "${missing[@]}"
    exit 0
  fi
  echo "setup: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The station page's npm packages (web/package-lock.json: nipplejs, playwright-core) into the
# default build tree; only when the lockfile changed. Other build trees get them from the CMake
# build (web/CMakeLists.txt), the same `npm ci`. Not for the aarch64 packages.
[ "$native" = 1 ] || exit 0
root="$(cd "$(dirname "$0")/.." && pwd)"
stamp="$root/build/web/node_modules/.package-lock.json"
if [ ! -f "$stamp" ] || [ "$root/web/package-lock.json" -nt "$stamp" ]; then
  mkdir -p "$root/build/web"
  cp "$root/web/package.json" "$root/web/package-lock.json" "$root/build/web/"
  (cd "$root/build/web" && npm ci --no-audit --no-fund --loglevel=error)
fi
