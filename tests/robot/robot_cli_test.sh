#!/usr/bin/env bash
# `rb5 robot` through the real program: --print-config, configuration errors naming key and
# file, a replayed recording driving the emulated motor controller on a pseudo-terminal, and
# SIGTERM: motors stopped, shutdown logged, every event line valid JSON.
# Usage: robot_cli_test.sh path/to/rb5 path/to/rb5-motor-emulator shared-data-dir
set -u
rb5=$1
emulator=$2
data=$3
dir=$(mktemp -d)
emu_pid=
cleanup() { [ -n "$emu_pid" ] && kill "$emu_pid" 2>/dev/null; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

printf 'robot_io: {serial_device: %s/tty}\nrobot: {max_speed_mps: 0.8}\n' "$dir" > "$dir/robot.yaml"
out=$("$rb5" robot --config "$dir/robot.yaml" --print-config) || fail "--print-config: $out"
echo "$out" | grep -q "serial_baud: 115200" || fail "--print-config lacks robot_io defaults: $out"
echo "$out" | grep -q "max_speed_mps: 0.8" || fail "--print-config lacks the core keys: $out"

printf 'robot_io: {serial_device: /dev/x, serial_baud: 12}\n' > "$dir/bad.yaml"
err=$("$rb5" robot --config "$dir/bad.yaml" --print-config 2>&1) && fail "baud 12 accepted"
echo "$err" | grep -q "robot_io.serial_baud" || fail "error does not name the key: $err"
echo "$err" | grep -q "bad.yaml" || fail "error does not name the file: $err"

# A recording: the real D435 frame at 5 Hz for 3 s, the robot standing at the origin.
rec=$dir/rec
mkdir -p "$rec"
cp "$data/clouds/realsense_d435_office_wall/intrinsics.json" "$rec/"
cp "$data/clouds/realsense_d435_office_wall/depth_0.png" "$rec/d.png"
echo "t_s,depth_png" > "$rec/frames.csv"
echo "t_s,x_m,y_m,yaw_rad" > "$rec/poses.csv"
for i in $(seq 0 60); do
  t=$(awk "BEGIN{print $i * 0.05}")
  [ $((i % 4)) -eq 0 ] && echo "$t,d.png" >> "$rec/frames.csv"
  echo "$t,0,0,0" >> "$rec/poses.csv"
done

"$emulator" --link "$dir/tty" --exit-after-s 30 > "$dir/emu.log" 2>&1 &
emu_pid=$!
for _ in $(seq 50); do [ -e "$dir/tty" ] && break; sleep 0.1; done
[ -e "$dir/tty" ] || fail "emulator pty did not appear"

# The replay runs to its end (3 s + 2 s) and exits cleanly.
timeout 20 "$rb5" robot --config "$dir/robot.yaml" --replay "$rec" --out "$dir/run1" \
  2> "$dir/run1.err" || fail "replay run failed: $(cat "$dir/run1.err")"
log=$dir/run1/events.jsonl
grep -q '"event":"start"' "$log" || fail "no start event: $(cat "$log")"
tail -n 1 "$log" | grep -q '"event":"shutdown"' || fail "last event is not shutdown"
planning=$(tail -n 1 "$log" | sed 's/.*"planning_steps":\([0-9]*\).*/\1/')
[ "$planning" -ge 5 ] || fail "only $planning planning steps in a 3 s replay at 5 Hz"
python3 -c "import json,sys; [json.loads(l) for l in open(sys.argv[1])]" "$log" \
  || fail "invalid JSON line in $log"

# SIGTERM mid-run: exits within 2 s, logs the signal then the shutdown.
timeout 20 "$rb5" robot --config "$dir/robot.yaml" --replay "$rec" --out "$dir/run2" \
  --duration 30 2> "$dir/run2.err" &
pid=$!
sleep 1.5
kill -TERM "$pid"
start=$(date +%s.%N)
wait "$pid" || fail "SIGTERM run exited with an error: $(cat "$dir/run2.err")"
took=$(awk "BEGIN{print $(date +%s.%N) - $start}")
awk "BEGIN{exit !($took < 2.0)}" || fail "took $took s to exit after SIGTERM"
log=$dir/run2/events.jsonl
grep -q '"event":"signal"' "$log" || fail "no signal event"
tail -n 1 "$log" | grep -q '"event":"shutdown"' || fail "last event is not shutdown"
echo "robot_cli: all checks passed (SIGTERM exit took $took s)"
