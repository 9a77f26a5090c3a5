#!/usr/bin/env bash
# Cross-builds rb5 for the robot's aarch64 Jetson (statically linked, cmake/toolchain-aarch64.cmake)
# into build-aarch64/, with the core, drive and radio test suites, and runs those under qemu-user.
#   scripts/build-aarch64.sh           set up, build build-aarch64/rb5 and the suites, run them
#   scripts/build-aarch64.sh --no-test set up and build build-aarch64/rb5 only (the Jetson install)
# Installing it: docs/robot.md, "The Jetson".
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
out=build-aarch64
jobs=$(nproc 2>/dev/null || echo 2)
run_tests=1
[ "${1:-}" = "--no-test" ] && run_tests=0

scripts/setup.sh aarch64

# libyaml-cpp-dev cannot be installed for arm64 beside the native one (not Multi-Arch: same in
# Debian 12): its .deb is unpacked into a private prefix, where only this build looks.
deps="$out/deps"
if [ ! -f "$deps/usr/lib/aarch64-linux-gnu/libyaml-cpp.a" ]; then
  mkdir -p "$deps/debs"
  (cd "$deps/debs" && apt-get download -qq libyaml-cpp-dev:arm64)
  dpkg-deb -x "$(ls "$deps"/debs/libyaml-cpp-dev_*_arm64.deb | head -1)" "$deps"
fi

cmake -S . -B "$out" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchain-aarch64.cmake" \
  -DCMAKE_BUILD_TYPE=Release -DRB5_STATIC_PREFIX="$root/$deps" -DRB5_BUILD_BENCH=OFF \
  -DRB5_BUILD_FIRMWARE=OFF >/dev/null

# Only what the Jetson runs and the three suites: every rb5_add_test of tests/{core,drive,radio}.
targets=(rb5)
if [ "$run_tests" = 1 ]; then
  mapfile -t suites < <(grep -rhoE "rb5_add_test\(NAME [A-Za-z0-9_]+" tests/core tests/drive \
    tests/radio | awk '{print $2}' | sort -u)
  targets+=("${suites[@]}")
fi
cmake --build "$out" -j"$jobs" --target "${targets[@]}"
file "$out/rb5" | grep -q "statically linked" || { echo "build-aarch64: $out/rb5 is not static" >&2; exit 1; }
echo "build-aarch64: $out/rb5 ($(du -h "$out/rb5" | cut -f1), aarch64, static)"

if [ "$run_tests" = 1 ]; then
  # Every test binary and every program the tests start runs through qemu-aarch64
  # (CMAKE_CROSSCOMPILING_EMULATOR and the wrappers of rb5_program_path). A failed test runs once
  # more: the radio link tests run emulators on the wall clock, and under qemu on a loaded
  # machine a join with 30 % loss once missed its 8 s bound (it passed on every rerun); a real
  # difference on ARM fails both times.
  ctest --test-dir "$out" -L 'core|drive|radio' --output-on-failure -j"$jobs" --timeout 300 \
    --repeat until-pass:2
fi
