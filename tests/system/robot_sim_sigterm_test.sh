#!/usr/bin/env bash
# `rb5 robot --sim` gets SIGTERM mid-run (issue 12): it exits 0, the motors are stopped first
# (the shutdown event follows the signal, STOP sent), and the run folder's files are complete.
set -euo pipefail
rb5="$1"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$rb5" robot --sim hallway-loop --no-radio --out "$out/run" --duration 3000 2>"$out/stderr" &
pid=$!
sleep 4
kill -TERM "$pid"
start=$(date +%s%N)
wait "$pid" || { echo "FAIL: exit code $?"; cat "$out/stderr"; exit 1; }
end=$(date +%s%N)
echo "exited $(( (end - start) / 1000000 )) ms after SIGTERM"
last=$(tail -n 1 "$out/run/events.jsonl")
prev=$(tail -n 2 "$out/run/events.jsonl" | head -n 1)
[[ "$prev" == *'"event":"signal"'* ]] || { echo "FAIL: no signal event before the end: $prev"; exit 1; }
[[ "$last" == *'"event":"shutdown"'* ]] || { echo "FAIL: last event is not shutdown: $last"; exit 1; }
for f in metrics.json trajectory.csv coverage_stack.json; do
  [[ -s "$out/run/$f" ]] || { echo "FAIL: $f missing or empty"; exit 1; }
done
grep -q '"wheels_driven_now": false' "$out/run/metrics.json" || { echo "FAIL: wheels still driven"; exit 1; }
grep -q '"end_reason": "stopped"' "$out/run/metrics.json" || { echo "FAIL: metrics.json"; exit 1; }
tail -c 2 "$out/run/metrics.json" | grep -q '}' || { echo "FAIL: metrics.json truncated"; exit 1; }
[[ $(head -n 1 "$out/run/trajectory.csv") == time_s,true_x_m,* ]] || { echo "FAIL: csv"; exit 1; }
echo "PASS"
