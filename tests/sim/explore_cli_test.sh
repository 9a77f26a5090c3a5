#!/usr/bin/env bash
# `rb5 explore` refuses bad arguments and unwritable output before the run, and exits non-zero
# when a result file could not be written (issue 9). Usage: explore_cli_test.sh path/to/rb5
set -u
rb5=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# A short run: 2 s of simulated time.
run() { timeout 60 "$rb5" explore --quiet --max-time 2 "$@"; }

# Values that were accepted silently.
for args in "--map-wall-height nan" "--map-wall-height inf" "--map-wall-height -1" \
            "--seed -1" "--seed 18446744073709551616" "--seed 1.5" "--rate nan" \
            "--max-time nan" "--latency nan" "--busy nan"; do
  # shellcheck disable=SC2086
  if err=$(run --out "$dir/never" $args 2>&1); then fail "$args accepted: $err"; fi
  opt=${args%% *}
  echo "$err" | grep -q -- "$opt" || fail "$args: message does not name $opt: $err"
  [ -e "$dir/never" ] && fail "$args: output written"
done
run --out "$dir/max-seed" --seed 18446744073709551615 >/dev/null 2>&1 || fail "seed 2^64-1 refused"
[ -s "$dir/max-seed/metrics.json" ] || fail "no metrics.json"

# --out is a file: refused before the run (no simulated time spent), the file untouched.
echo keep > "$dir/a_file"
err=$(run --out "$dir/a_file" 2>&1) && fail "--out at a file accepted"
echo "$err" | grep -q "not a folder" || fail "unclear message for --out at a file: $err"
echo "$err" | grep -q "coverage" && fail "--out at a file failed only after the run: $err"
[ "$(cat "$dir/a_file")" = keep ] || fail "the file at --out was changed"

# A full disk: metrics.json on /dev/full must fail the program, naming the file.
mkdir "$dir/full"
ln -s /dev/full "$dir/full/metrics.json"
err=$(run --out "$dir/full" 2>&1) && fail "metrics.json on a full disk: exit 0"
echo "$err" | grep -q "metrics.json" || fail "full disk: message does not name metrics.json: $err"

# A FIFO as world or configuration: refused at once, not a hang.
mkfifo "$dir/fifo.yaml"
err=$(run --out "$dir/f1" --world "$dir/fifo.yaml" 2>&1)
rc=$?
[ $rc -ne 0 ] && [ $rc -ne 124 ] || fail "FIFO world: rc $rc (124 = hung): $err"
echo "$err" | grep -q "FIFO" || fail "FIFO world: unclear message: $err"
err=$(run --out "$dir/f2" --config "$dir/fifo.yaml" 2>&1)
rc=$?
[ $rc -ne 0 ] && [ $rc -ne 124 ] || fail "FIFO config: rc $rc (124 = hung): $err"
echo "$err" | grep -q "FIFO" || fail "FIFO config: unclear message: $err"
echo "explore_cli: all checks passed"
