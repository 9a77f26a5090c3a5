#!/usr/bin/env bash
# Issue 9, through the real programs: `rb5 drive` refuses a velocity beyond the robot's limits
# before it opens the port, and `rb5-motor-emulator --link` never removes an existing file.
# The radio emulator's --link-robot/--link-base share the pseudo-terminal link code.
# Usage: drive_cli_test.sh path/to/rb5 path/to/rb5-motor-emulator path/to/rb5-radio-emulator
set -u
rb5=$1
emulator=$2
radio_emulator=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
port=$dir/no-such-port

for args in "--velocity 1e9" "--velocity -0.6" "--omega 5" "--velocity nan" "--omega inf" \
            "--left nan" "--duration nan"; do
  # shellcheck disable=SC2086
  err=$(timeout 20 "$rb5" drive --port "$port" $args 2>&1) && fail "$args accepted"
  echo "$err" | grep -q -- "${args%% *}" || fail "$args: message does not name the option: $err"
  echo "$err" | grep -q "no-such-port" && fail "$args: refused only by the missing port: $err"
done
err=$(timeout 20 "$rb5" drive --port "$port" --velocity 1e9 2>&1)
echo "$err" | grep -q "outside the robot's limit" || fail "unclear message: $err"
# Within the limits: the command gets as far as the (missing) port.
err=$(timeout 20 "$rb5" drive --port "$port" --velocity 0.4 --omega -0.5 \
  --connect-timeout 0.2 2>&1) && fail "no port?"
echo "$err" | grep -q "no-such-port" || fail "0.4 m/s did not reach the port: $err"
# The limits come from the configuration.
printf 'robot: {max_speed_mps: 2.0}\n' > "$dir/fast.yaml"
err=$(timeout 20 "$rb5" drive --port "$port" --config "$dir/fast.yaml" --velocity 1.5 \
  --connect-timeout 0.2 2>&1)
echo "$err" | grep -q "no-such-port" || fail "1.5 m/s under a 2 m/s limit refused: $err"

# --link at an existing regular file: refused, the file kept.
echo precious > "$dir/notes.txt"
err=$(timeout 20 "$emulator" --link "$dir/notes.txt" --exit-after-s 0.2 2>&1) \
  && fail "--link over a regular file accepted: $err"
[ "$(cat "$dir/notes.txt")" = precious ] || fail "the file at --link was removed or changed"
echo "$err" | grep -q "refusing to replace" || fail "unclear --link message: $err"
# A fresh name works and is removed again at exit.
timeout 20 "$emulator" --link "$dir/ttyRB5" --exit-after-s 0.2 >/dev/null || fail "fresh --link"
[ -e "$dir/ttyRB5" ] || [ -L "$dir/ttyRB5" ] && fail "link left behind"
err=$(timeout 20 "$radio_emulator" --link-base "$dir/notes.txt" 2>&1) \
  && fail "--link-base over a regular file accepted: $err"
[ "$(cat "$dir/notes.txt")" = precious ] || fail "the file at --link-base was removed or changed"
echo "$err" | grep -q "refusing to replace" || fail "unclear --link-base message: $err"
echo "drive_cli: all checks passed"
