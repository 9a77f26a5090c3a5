#!/usr/bin/env bash
# Every test on a fresh Debian 12 machine: set up, build, and run
#  1. the firmware core cross-compiled for the Teensy 4.0 (Cortex-M7), with its size,
#  2. the libFuzzer targets for a fixed budget each (RB5_FUZZ_SECONDS, default 30), one per core
#     at a time,
#  3. all GoogleTest suites under AddressSanitizer + UndefinedBehaviorSanitizer,
#  4. the aarch64 (Jetson) cross build, static, with the core, drive and radio suites under
#     qemu-user (scripts/build-aarch64.sh; RB5_SKIP_AARCH64=1 skips it),
#  5. all GoogleTest suites in the Release build, the ROS 1 graph tests included (label `ros`,
#     on a real ROS master; the closing line is ctest's summary).
# Set RB5_QUICK=1 to run only step 5. The GCC builds use precompiled headers (RB5_PCH, off under
# ccache); what each step costs and why: docs/testing.md.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
scripts/setup.sh
aarch64=0
if [ "${RB5_QUICK:-0}" != "1" ] && [ "${RB5_SKIP_AARCH64:-0}" != "1" ]; then
  aarch64=1
  # The aarch64 step's packages download while steps 1-3 compile (network, not CPU); step 4
  # installs them from apt's cache.
  mkdir -p build-aarch64
  RB5_SETUP_DOWNLOAD_ONLY=1 scripts/setup.sh aarch64 >build-aarch64/download.log 2>&1 &
  aarch64_download=$!
fi

if [ "${RB5_QUICK:-0}" != "1" ]; then
  echo "== firmware: Cortex-M7 cross build"
  scripts/build-firmware.sh

  echo "== fuzz: libFuzzer targets (clang)"
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRB5_FUZZ=ON \
    -DRB5_BUILD_TESTS=OFF -DRB5_BUILD_BENCH=OFF -DRB5_BUILD_FIRMWARE=OFF >/dev/null
  cmake --build build-fuzz -j"$jobs" --target rb5_fuzz_all
  seconds=${RB5_FUZZ_SECONDS:-30}
  # One fuzz target per core at a time, each with its own full budget: a libFuzzer run is one
  # busy process, so on 2 cores two of them take the wall time of one.
  fuzz_one() {
    local f=$1 name corpus seeds
    name=$(basename "$f")
    corpus="build-fuzz/corpus/$name"
    mkdir -p "$corpus"
    seeds="fuzz/seeds/${name#fuzz_}"
    [ -d "$seeds" ] || seeds=""
    if "$f" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 \
      "$corpus" $seeds 2>"build-fuzz/$name.log"; then
      echo "-- $name for ${seconds}s: $(grep -E "stat::number_of_executed_units" \
        "build-fuzz/$name.log" | tail -1)"
    else
      echo "-- $name FAILED"; tail -50 "build-fuzz/$name.log"; return 1
    fi
  }
  # In batches of $jobs: every target has the same budget, so a batch ends when its first does.
  fuzz_failed=0
  pids=()
  for f in build-fuzz/fuzz/fuzz_* ""; do
    if [ -n "$f" ] && [ -x "$f" ]; then
      fuzz_one "$f" &
      pids+=($!)
    fi
    if [ ${#pids[@]} -ge "$jobs" ] || { [ -z "$f" ] && [ ${#pids[@]} -gt 0 ]; }; then
      for pid in "${pids[@]}"; do wait "$pid" || fuzz_failed=1; done
      pids=()
    fi
  done
  [ "$fuzz_failed" = 0 ] || { echo "fuzz: a target failed (its log is above)"; exit 1; }

  echo "== tests under AddressSanitizer + UBSan"
  # The ROS adapter's tests run in the Release build only (ROS's own libraries are not built
  # with the sanitizers, and the graph test is timing-bound).
  # -g1 (line tables) instead of RelWithDebInfo's -g: the same -O2 code, and stack traces keep
  # function, file and line, at a fifth to a third less compiler CPU (docs/testing.md). Only what
  # ctest runs: no examples (the Release build compiles them), benchmarks or firmware.
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
    -DRB5_SANITIZE=ON -DRB5_BUILD_BENCH=OFF -DRB5_BUILD_EXAMPLES=OFF -DRB5_BUILD_FIRMWARE=OFF \
    -DRB5_ROS=OFF >/dev/null
  cmake --build build-asan -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    LSAN_OPTIONS=suppressions="$PWD/scripts/lsan.supp" \
    ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 300

  if [ "$aarch64" = 1 ]; then
    echo "== aarch64 (Jetson): static cross build, core/drive/radio suites under qemu-user"
    wait "$aarch64_download" || { cat build-aarch64/download.log; exit 1; }
    scripts/build-aarch64.sh
  fi
fi

echo "== tests (Release)"
scripts/build.sh -DRB5_ROS=ON
ctest --test-dir build --output-on-failure -j"$jobs" --timeout 300
