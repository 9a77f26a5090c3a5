#!/usr/bin/env bash
# The 2-hour soak of issue 12: `rb5 robot --sim` (the system test harness) for 7200 simulated
# seconds on the largest map of ../shared/data/maps (or $RB5_SOAK_WORLD) with the issue's faults
# injected at random (seeded), on the ASan build (LeakSanitizer included) and on Release.
# Checks: no crash, no leak, 0 collisions, every fault noticed in the log, resident set growth
# under 10 % (sampled). Long: run it alone (not in parallel with other builds or tests).
#   scripts/soak.sh [SECONDS] [SEED]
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
for build in build-soak-release build-soak-asan; do
  if [[ $build == *asan ]]; then
    opts=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DRB5_SANITIZE=ON -DRB5_BUILD_BENCH=OFF
          -DRB5_BUILD_FIRMWARE=OFF)
  else
    opts=(-DCMAKE_BUILD_TYPE=Release -DRB5_BUILD_BENCH=OFF -DRB5_BUILD_FIRMWARE=OFF)
  fi
  cmake -S . -B "$build" "${opts[@]}" >/dev/null
  cmake --build "$build" -j2 --target rb5_system_soak_test
  RB5_SOAK_S="$seconds" RB5_SOAK_SEED="$seed" RB5_SOAK_WORLD="$world" \
    ASAN_OPTIONS=detect_leaks=1 \
    "$build/tests/system/rb5_system_soak_test" --gtest_filter='*Soak*' | tee "$build/soak.log"
done
