#!/usr/bin/env bash
# The 2-hour soak of issue 12: `rb5 robot --sim` (the system test harness) for 7200 simulated
# seconds on the largest map of ../shared/data/maps (or $RB5_SOAK_WORLD) with the issue's faults
# injected at random (seeded), on the ASan build (LeakSanitizer included) and on Release.
# Checks: no crash, no leak, 0 collisions, every fault noticed in the log, resident set growth
# under 10 % (sampled). Long: run it alone (not in parallel with other builds or tests).
#   scripts/soak.sh [SECONDS] [SEED]
# RB5_SOAK_BUILDS: the builds to run (default "release asan"); RB5_SOAK_RELEASE_DIR /
# RB5_SOAK_ASAN_DIR: their folders (default build-soak-release / build-soak-asan, so an existing
# build with the same options can be reused); RB5_SOAK_RADIO=0: without the LoRa pair;
# RB5_SOAK_NICE: the soak's nice level (default 5: the machine is shared).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-7200}"
seed="${2:-7}"
export CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}"
# The largest world of ../shared/data/maps by reachable free area: mine_bruceton (3348 m^2,
# `reachable_free_area_m2` in `rb5 bench`'s results.csv; willow_garage_full is next at 2531 m^2).
# Not the largest image file: a PNG's size says nothing of its area (mine_bruceton's is 16 kB).
world="${RB5_SOAK_WORLD:-../shared/data/maps/mine_bruceton/map.yaml}"
[[ -f "$world" || -n "${RB5_SOAK_WORLD:-}" ]] || world=hallway-tunnel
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
  nice -n "${RB5_SOAK_NICE:-5}" cmake --build "$build" -j2 --target rb5_system_soak_test
  RB5_SOAK_S="$seconds" RB5_SOAK_SEED="$seed" RB5_SOAK_WORLD="$world" \
    ASAN_OPTIONS=detect_leaks=1 \
    nice -n "${RB5_SOAK_NICE:-5}" /usr/bin/time -v "$build/tests/system/rb5_system_soak_test" --gtest_filter='*Soak*' \
    2> >(tee "$build/soak.time" >&2) | tee "$build/soak.log"
done
