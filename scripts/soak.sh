#!/usr/bin/env bash
# The 2-hour soak of issue 12: `rb5 robot --sim` (the system test harness) for 7200 simulated
# seconds on the largest map of ../shared/data/maps (or $RB5_SOAK_WORLD) with the issue's faults
# injected at random (seeded), on the ASan build (LeakSanitizer included) and on Release.
# Checks: no crash, no leak, 0 collisions, every fault noticed in the log, resident set growth
# under 10 % (sampled). Long: run it alone (not in parallel with other builds or tests).
#   scripts/soak.sh [SECONDS] [SEED]
# RB5_SOAK_BUILDS: the builds to run (default "release asan"); RB5_SOAK_RELEASE_DIR /
# RB5_SOAK_ASAN_DIR: their folders (default build-soak-release / build-soak-asan, so an existing
# build with the same options can be reused); RB5_SOAK_RADIO=0: without the LoRa pair.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-7200}"
seed="${2:-7}"
export CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}"
world="${RB5_SOAK_WORLD:-}"
if [[ -z "$world" ]]; then
  # The largest map_server map (by its image's size) and its YAML.
  image=$(ls -S ../shared/data/maps/*/*.pgm ../shared/data/maps/*/*.png 2>/dev/null | head -n 1 || true)
  world=$(ls "$(dirname "${image:-.}")"/*.yaml 2>/dev/null | head -n 1 || true)
  [[ -n "$world" ]] || world=hallway-tunnel
fi
echo "soak: $seconds s simulated on $world, seed $seed"
for kind in ${RB5_SOAK_BUILDS:-release asan}; do
  if [[ $kind == asan ]]; then
    build="${RB5_SOAK_ASAN_DIR:-build-soak-asan}"
    opts=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DRB5_SANITIZE=ON -DRB5_BUILD_BENCH=OFF
          -DRB5_BUILD_FIRMWARE=OFF)
  else
    build="${RB5_SOAK_RELEASE_DIR:-build-soak-release}"
    opts=(-DCMAKE_BUILD_TYPE=Release -DRB5_BUILD_BENCH=OFF -DRB5_BUILD_FIRMWARE=OFF)
  fi
  cmake -S . -B "$build" "${opts[@]}" >/dev/null
  cmake --build "$build" -j2 --target rb5_system_soak_test
  RB5_SOAK_S="$seconds" RB5_SOAK_SEED="$seed" RB5_SOAK_WORLD="$world" \
    ASAN_OPTIONS=detect_leaks=1 \
    /usr/bin/time -v "$build/tests/system/rb5_system_soak_test" --gtest_filter='*Soak*' \
    2> >(tee "$build/soak.time" >&2) | tee "$build/soak.log"
done
