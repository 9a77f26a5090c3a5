#!/usr/bin/env bash
# Installs every Debian 12 package rb5 needs to build, test and run. Idempotent: packages that
# are already installed are not touched, and nothing is downloaded when all are there.
# `scripts/setup.sh aarch64` installs the aarch64 cross build's packages instead (Debian's
# multiarch: the arm64 architecture, the :arm64 -dev packages, the cross compiler, qemu-user).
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
)
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
if [ "${1:-}" = "aarch64" ]; then
  # The static Jetson build (scripts/build-aarch64.sh). The header-only packages (Eigen,
  # nlohmann-json, CLI11, Boost) are arch-independent: the native ones serve. libyaml-cpp-dev is
  # not Multi-Arch: same in Debian 12, so build-aarch64.sh unpacks its arm64 .deb instead.
  PACKAGES=(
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
  exit 0
fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
