#!/usr/bin/env bash
# `rb5 radio` end to end: keygen, encode, decode; a tampered frame and a world-readable key file
# fail with a clear message and a non-zero exit. Usage: radio_cli_test.sh path/to/rb5
set -u
rb5=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

[ "$("$rb5" radio airtime --sf 7 --bw 125 --cr 4/5 --payload 10)" = "41.216 ms" ] || fail "airtime SF7"
[ "$("$rb5" radio airtime --sf 12 --bw 125 --cr 4/5 --payload 10)" = "991.232 ms" ] || fail "airtime SF12"

"$rb5" radio keygen --key "$dir/link.key" >/dev/null || fail "keygen"
[ "$(stat -c %a "$dir/link.key")" = "600" ] || fail "key mode"
"$rb5" radio keygen --key "$dir/link.key" 2>/dev/null && fail "keygen overwrote a key"

hex=$("$rb5" radio encode --key "$dir/link.key" --robot-id 4 --counter 12 --type mode \
      --mode emergency_stop 2>/dev/null) || fail "encode"
[ ${#hex} -eq 18 ] || fail "mode frame should be 9 bytes, got '$hex'"
out=$("$rb5" radio decode --key "$dir/link.key" --robot-id 4 "$hex") || fail "decode: $out"
echo "$out" | grep -q "counter 12 .*mode emergency_stop" || fail "decode printed '$out'"

drive=$("$rb5" radio encode --key "$dir/link.key" --robot-id 4 --counter 13 --type drive \
        --turn 100 --forward -100 2>/dev/null) || fail "encode drive"
[ ${#drive} -le 24 ] || fail "drive frame longer than 12 bytes: $drive"

# Flip one bit in each byte: every variant must be refused with a reason, exit code non-zero.
for ((i = 0; i < ${#hex}; i += 2)); do
  byte=$(( 16#${hex:i:2} ^ 0x10 ))
  tampered="${hex:0:i}$(printf '%02X' "$byte")${hex:i+2}"
  if err=$("$rb5" radio decode --key "$dir/link.key" --robot-id 4 "$tampered" 2>&1); then
    fail "tampered frame $tampered accepted: $err"
  fi
  echo "$err" | grep -q "frame rejected" || fail "unclear message for $tampered: $err"
done

"$rb5" radio decode --key "$dir/link.key" --robot-id 5 "$hex" 2>&1 | grep -q "wrong_robot" \
  || fail "other robot id not refused"
chmod 644 "$dir/link.key"
err=$("$rb5" radio decode --key "$dir/link.key" --robot-id 4 "$hex" 2>&1) && fail "0644 key accepted"
echo "$err" | grep -q "chmod 600" || fail "unclear key-mode message: $err"
echo "ok"
