#!/usr/bin/env bash
# `rb5 explore --station` through the real program, briefly: the page is served at the printed
# address, the printed one-off user logs in, the simulated robot joins the station over the
# emulated RN2903 pair (a link session in metrics.json), the run ends at --max-time with its
# files written; a bad --station and another planner are refused naming what is wrong.
# Usage: explore_station_cli_test.sh path/to/rb5 world.yaml
set -u
rb5=$1
world=$2
dir=$(mktemp -d)
pid=
cleanup() { [ -n "$pid" ] && kill "$pid" 2>/dev/null; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; [ -f "$dir/stdout" ] && cat "$dir/stdout"; exit 1; }

err=$("$rb5" explore --world "$world" --station 8080 --out "$dir/bad" 2>&1) && fail "--station 8080 accepted"
echo "$err" | grep -q -- "--station: must be address:port" || fail "bad --station: $err"
err=$("$rb5" explore --world "$world" --station :0 --planner frontier --out "$dir/bad" 2>&1) &&
  fail "--planner frontier accepted with --station"
echo "$err" | grep -q "planner frontier" || fail "another planner: $err"

"$rb5" explore --world "$world" --station 127.0.0.1:0 --max-time 6 --quiet --out "$dir/out" \
  > "$dir/stdout" 2> "$dir/stderr" &
pid=$!
line=
for _ in $(seq 1 300); do
  line=$(grep -m1 "^open http://" "$dir/stdout" 2>/dev/null) && break
  sleep 0.1
done
[ -n "$line" ] || fail "no address printed"
url=$(echo "$line" | sed -E 's|^open (http://[^ ]+/) .*|\1|')
password=$(echo "$line" | sed -E 's|.*password ([A-Za-z0-9]+) .*|\1|')
page=$(curl -s -o /dev/null -w '%{http_code}' "$url") || fail "GET $url"
[ "$page" = 200 ] || fail "GET $url: $page"
headers=$(curl -s -D - -o /dev/null -H 'Content-Type: application/json' \
  --data "{\"user\":\"operator\",\"password\":\"$password\"}" "${url}api/login")
echo "$headers" | grep -qi "^set-cookie: rb5_session=.*HttpOnly" || fail "login refused: $headers"
wrong=$(curl -s -o /dev/null -w '%{http_code}' -H 'Content-Type: application/json' \
  --data '{"user":"operator","password":"not-the-one"}' "${url}api/login")
[ "$wrong" = 401 ] || fail "a wrong password got $wrong"
wait "$pid"
rc=$?
pid=
[ "$rc" = 0 ] || fail "exit status $rc: $(cat "$dir/stderr")"
grep -q "max_time after 6.0 s" "$dir/stdout" || fail "did not end at --max-time"
for f in events.jsonl metrics.json trajectory.csv coverage_stack.json; do
  [ -s "$dir/out/$f" ] || fail "$f not written"
done
python3 - "$dir/out/metrics.json" <<'PY' || fail "metrics.json"
import json, sys
m = json.load(open(sys.argv[1]))
assert m["radio"]["robot_sessions"] >= 1, m["radio"]
assert m["radio"]["robot_driver"]["frames_sent"] >= 1, m["radio"]
PY
echo "ok: $(grep -m1 'max_time' "$dir/stdout")"
