#!/usr/bin/env bash
# Builds rb5 in Release (build/, as scripts/build.sh) and runs every Google Benchmark program it
# finds (build/bench/*/rb5_bench_*). Arguments go to each program, e.g.
#   scripts/bench.sh --benchmark_filter=Perception --benchmark_repetitions=5
# Timings are only meaningful on an otherwise idle machine; compare the CPU column on a busy one.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
found=0
for program in build/bench/*/rb5_bench_*; do
  [ -x "$program" ] || continue
  found=1
  echo "== $program"
  "$program" "$@"
done
if [ "$found" = 0 ]; then
  echo "bench: no benchmark programs under build/bench/ (is RB5_BUILD_BENCH off?)" >&2
  exit 1
fi
