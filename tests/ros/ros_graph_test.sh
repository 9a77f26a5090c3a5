#!/usr/bin/env bash
# The ROS graph on a real ROS master (loopback, a free port): rosmaster, rb5_sim_node (the
# simulated RealSense + RTAB-Map), rb5_ros_node and rb5_ros_checker (which records the topics).
#  1. exploration: hallway-loop for RB5_ROS_TEST_TIME_S simulated seconds; the coverage truth
#     and the collisions come from the simulator's topics; the coverage must be within 3 points of
#     `rb5 explore` over the same time (the range of seeds 1-3), with 0 collisions; on the same
#     simulator run `rb5 robot --ros` (the robot program, under the namespace robot, its wheel
#     command on /robot/cmd_vel) plans on the ROS frames and publishes rb5_ros_node's outputs;
#  2. replay: the run's inputs (and /clock), recorded with rosbag, played into a fresh rb5 node
#     (no simulator) in lock-step: its first RB5_ROS_TEST_PHIS chosen path functions must be the
#     live run's (the bag is played only up to a little after the live run chose them);
#  3. the person: tests/ros/data/constriction.yaml, where the explorer starts in a passage it
#     refuses and asks for help; the simulator node's scripted person answers through the rb5
#     node's teleop topics, and the explorer goes on in the hallway beyond; 3b. that run's bag
#     (the teleop topics too) replayed: all its chosen path functions, across the hand-back;
#  4. bad messages: rb5_ros_bad_input against another fresh node (wall clock).
# Phases 1-3b run in lock-step (rb5_sim_node and lock_step_play.py hold /clock until the rb5
# node has stepped: docs/ros.md, "Lock-step"); the real-time factors are top speeds.
# One rosmaster for all. Usage:
#   ros_graph_test.sh RB5 RB5_ROS_NODE RB5_SIM_NODE RB5_ROS_CHECKER RB5_ROS_BAD_INPUT MOTOR_EMULATOR
set -euo pipefail
RB5=$1 NODE=$2 SIM=$3 CHECKER=$4 BAD=$5 EMU=$6
SIM_TIME_S=${RB5_ROS_TEST_TIME_S:-60}
FACTOR=${RB5_ROS_TEST_REALTIME_FACTOR:-4}
PHIS=${RB5_ROS_TEST_PHIS:-20}
WORLD=${RB5_ROS_TEST_WORLD:-hallway-loop}
PERSON_TIME_S=${RB5_ROS_TEST_PERSON_TIME_S:-40}
PERSON_FACTOR=${RB5_ROS_TEST_PERSON_REALTIME_FACTOR:-6}
here=$(cd "$(dirname "$0")" && pwd)
SECONDS=0
phase_start=0
phase_done() { echo "[$1: $((SECONDS - phase_start)) s]"; phase_start=$SECONDS; }

work=$(mktemp -d /tmp/rb5-ros-test.XXXXXX)
pids=()
cleanup() {
  # Our own processes only, by pid: SIGINT (ROS nodes shut down cleanly), then SIGTERM.
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  sleep 0.5
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  if [ "${KEEP_WORK:-0}" = 1 ]; then echo "work folder: $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; for f in "$work"/*.log; do echo "--- $f"; tail -n 30 "$f"; done >&2; exit 1; }

port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOME=$work/ros_home
export ROS_LOG_DIR=$work/ros_log PYTHONPATH=${PYTHONPATH:-}
rosmaster --core -p "$port" >"$work/master.log" 2>&1 &
master=$!
pids+=("$master")
master_call() {
  /usr/bin/python3 -c "import sys, xmlrpc.client as x; p = x.ServerProxy('$ROS_MASTER_URI'); $1"
}
for _ in $(seq 100); do master_call 'p.getSystemState("/t")' 2>/dev/null && break; sleep 0.1; done
master_call 'p.getSystemState("/t")' >/dev/null || fail "rosmaster did not start on port $port"

# Waits (up to 60 s) until the master has PUBLISHER (the rb5 node /rb5 unless given) publishing
# TOPIC and SUBSCRIBER subscribed to it, then a little more for the connection: no decision goes
# unrecorded.
wait_linked() {
  local publisher=${3:-/rb5}
  master_call "import time
for _ in range(600):
    s = p.getSystemState('/t')[2]
    pubs, subs = dict(s[0]), dict(s[1])
    if '$publisher' in pubs.get('$1', []) and '$2' in subs.get('$1', []): break
    time.sleep(0.1)
else:
    sys.exit('$2 is not linked to $publisher on $1')" || fail "$2 is not linked to $publisher on $1"
  sleep 0.5
}
stop() {  # stop one process of ours by pid and wait for it
  kill -INT "$1" 2>/dev/null || true
  for _ in $(seq 50); do kill -0 "$1" 2>/dev/null || return 0; sleep 0.1; done
  kill -TERM "$1" 2>/dev/null || true
  wait "$1" 2>/dev/null || true
}
# The world's boundary V, as `rb5 explore` gives it to the explorer (the simulator node does not
# publish it).
boundary_of() {
  local file="$here/../../worlds/$1.yaml"
  [ -f "$file" ] || file=$1
  /usr/bin/python3 -c "import sys, yaml; b = yaml.safe_load(open(sys.argv[1])).get('boundary') or []; print('[' + ','.join(str(float(v)) for p in b for v in p) + ']')" "$file"
}
boundary=$(boundary_of "$WORLD")
# A frame is refused when it is older than ~frame_age_limit_s of ROS time when planned: on a
# starved machine the node falls that far behind the simulator's (or the bag's) clock and plans
# on other frames than a fresh node would, so the graph runs with 2 s (the refusal itself is
# checked in phase 4 with 0.5 s).
node_args=(_min_planning_interval_s:=0.3 _frame_age_limit_s:=2.0)
# The graphs run in lock-step (the simulator, or the bag's player, holds its clock each tick until
# the rb5 node has taken the tick's inputs and stepped on them): a starved machine slows them, it
# does not change their decisions.
lock_step=(_lock_step:=true)
if [ "$boundary" != "[]" ]; then node_args+=(_boundary:="$boundary"); fi
json_field() { /usr/bin/python3 -c "import json,sys; v = json.loads(sys.argv[1]); [v := v[k] for k in sys.argv[2].split('.')]; print(v)" "$1" "$2"; }
inputs=(/camera/depth/image_rect_raw /camera/depth/camera_info /tf /tf_static)

# rviz/rb5.rviz shows only what the graph publishes: each topic it names has a publisher, and the
# rb5/ ones are the rb5 node's (asked of the master while the graph runs, up to 60 s wall).
rviz_topics_check() {
  /usr/bin/python3 - "$here/../../rviz/rb5.rviz" <<'PY'
import os, sys, time, xmlrpc.client, yaml
def topics(node):
    if isinstance(node, dict):
        for k, v in node.items():
            if k in ("Topic", "Marker Topic", "Image Topic") and isinstance(v, str): yield v
            else: yield from topics(v)
    elif isinstance(node, list):
        for v in node: yield from topics(v)
names = sorted(set(topics(yaml.safe_load(open(sys.argv[1])))))
master = xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"])
for _ in range(120):
    pubs = dict(master.getSystemState("/t")[2][0])
    bad = [t for t in names if not pubs.get(t) or (t.startswith("/rb5/") and "/rb5" not in pubs[t])]
    if names and not bad: break
    time.sleep(0.5)
print(("rviz: topics without a publisher (or not the rb5 node's): " + " ".join(bad)) if bad or not names
      else "rviz: every topic in rviz/rb5.rviz is published: " + " ".join(names))
PY
}

# 1. The live run. rosbag record keeps the inputs, /clock and the simulator's tick manifests
# (/rb5_sim/tick: what each tick published), from which the replay rebuilds the ticks.
rosbag record -O "$work/run.bag" "${inputs[@]}" /clock /rb5_sim/tick __name:=record >"$work/record.log" 2>&1 &
record=$!; pids+=("$record")
sleep 1
master_call 'p.setParam("/t", "/use_sim_time", True)' >/dev/null
"$CHECKER" "$work/live.txt" __name:=checker_live >"$work/checker_live.log" 2>&1 &
checker=$!; pids+=("$checker")
"$NODE" "${node_args[@]}" "${lock_step[@]}" __name:=rb5 >"$work/node_live.log" 2>&1 &
node=$!; pids+=("$node")
wait_linked /rb5/chosen_phi /checker_live
# The robot program on the same run: `rb5 robot --ros` for 20 s of ROS time (the simulated
# clock), its Teensy the emulated one on a pty (idle: ~output cmd_vel).
"$EMU" --link "$work/tty" --exit-after-s 300 >"$work/emu.log" 2>&1 &
emu=$!; pids+=("$emu")
for _ in $(seq 50); do [ -e "$work/tty" ] && break; sleep 0.1; done
[ -e "$work/tty" ] || fail "the motor emulator's pty did not appear"
printf 'robot_io: {serial_device: %s/tty}\n' "$work" >"$work/robot.yaml"
# The robot program under the namespace robot (ROS_NAMESPACE), its wheel command on /cmd_vel's
# place there (~output cmd_vel, /robot/cmd_vel: the body is the rb5 node's); its private
# parameters from the master (rb5 robot takes no ROS arguments).
master_call 'p.setParam("/t", "/robot/rb5_robot/output", "cmd_vel"); p.setParam("/t", "/robot/rb5_robot/cmd_vel_topic", "/robot/cmd_vel"); p.setParam("/t", "/robot/rb5_robot/frame_age_limit_s", 2.0)' >/dev/null
"$CHECKER" "$work/robot.txt" robot __name:=checker_robot >"$work/checker_robot.log" 2>&1 &
checker_robot=$!; pids+=("$checker_robot")
ROS_NAMESPACE=robot "$RB5" robot --config "$work/robot.yaml" --ros --duration 20 \
  --out "$work/robot_ros" >"$work/robot_ros.log" 2>&1 &
robot=$!; pids+=("$robot")
wait_linked /robot/rb5/state /checker_robot /robot/rb5_robot
t0=$(date +%s.%N)
# Three on the depth topic and /tf: the rb5 node, the robot program and the recorder.
"$SIM" _world:="$WORLD" _seed:=1 _max_time_s:="$SIM_TIME_S" _realtime_factor:="$FACTOR" \
  _wait_for_subscribers:=3 "${lock_step[@]}" __name:=rb5_sim >"$work/sim.log" 2>&1 &
sim=$!; pids+=("$sim")
rviz_check=$(rviz_topics_check)
# Every output of rb5_ros_node is the robot program's too (the same publishers), and its
# take-over services are up once it runs (asked of the master while the graph runs, up to 60 s).
master_call "import time
for _ in range(120):
    s = p.getSystemState('/t')[2]
    pubs, srvs = dict(s[0]), dict(s[2])
    want = ['/robot/rb5/' + t for t in ('explored', 'plan_markers', 'coverage_stack', 'state', 'chosen_phi', 'events')] + ['/robot/cmd_vel', '/diagnostics']
    bad = [t for t in want if '/robot/rb5_robot' not in pubs.get(t, [])]
    bad += [v for v in ('take_over', 'hand_back', 'hold', 'estop', 'release_estop') if '/robot/rb5_robot/' + v not in srvs]
    if not bad: break
    time.sleep(0.5)
sys.exit('rb5 robot --ros does not publish / serve: ' + ' '.join(bad) if bad else 0)" ||
  fail "rb5 robot --ros lacks some of rb5_ros_node's outputs"
wait "$sim" || fail "rb5_sim_node failed"
wait "$robot" || fail "rb5 robot --ros failed"
t1=$(date +%s.%N)
echo "$rviz_check"
case "$rviz_check" in "rviz: every"*) ;; *) fail "$rviz_check" ;; esac
sleep 1
stop "$node"; stop "$record"; stop "$checker"
phase_done "live run"
stop "$emu"
shutdown_event=$(grep '"event":"shutdown"' "$work/robot_ros/events.jsonl" | tail -n 1 || true)
[ -n "$shutdown_event" ] || fail "rb5 robot --ros logged no shutdown"
robot_steps=$(json_field "$shutdown_event" planning_steps)
robot_frames=$(json_field "$shutdown_event" frames_received)
stop "$checker_robot"
robot_state=$(grep '^/robot/rb5/state ' "$work/robot.txt" | tail -n 1 | cut -d' ' -f2- || true)
[ -n "$robot_state" ] || fail "no /robot/rb5/state from rb5 robot --ros"
robot_state_steps=$(json_field "$robot_state" planning_steps)
robot_phis=$(grep -c '^/robot/rb5/chosen_phi ' "$work/robot.txt" || true)
robot_moving=$(awk '$1 == "/robot/cmd_vel" && ($2 > 0.01 || $2 < -0.01) {n++} END {print n + 0}' "$work/robot.txt")
echo "rb5 robot --ros: 20 s of ROS time: $robot_frames frames received, $robot_steps planning steps; on ROS: state $robot_state_steps planning steps, $robot_phis phis chosen, $robot_moving moving /robot/cmd_vel"
# 2 Hz frames, less the simulated computer's busy periods, over 20 s.
[ "$robot_steps" -ge 20 ] || fail "rb5 robot --ros planned only $robot_steps times on the ROS frames"
# Its outputs carry its decisions: the state counts the planning (the last one may come after
# the last published state), phis are chosen, and its wheel command moves on /robot/cmd_vel.
[ "$robot_state_steps" -ge 20 ] || fail "rb5 robot --ros: its rb5/state says $robot_state_steps planning steps"
[ "$robot_phis" -ge 1 ] || fail "rb5 robot --ros chose no phi on /robot/rb5/chosen_phi"
[ "$robot_moving" -ge 20 ] || fail "rb5 robot --ros: only $robot_moving moving commands on /robot/cmd_vel"
! grep -q '"what":"source"' "$work/robot_ros/events.jsonl" || fail "rb5 robot --ros: a source failed"
status=$(grep '^/rb5_sim/status ' "$work/live.txt" | tail -n 1 | cut -d' ' -f2- || true)
[ -n "$status" ] || fail "no /rb5_sim/status from the simulator"
if [ "$boundary" != "[]" ]; then
  grep -q 'exploration boundary from ~boundary' "$work/node_live.log" || fail "the node did not take ~boundary"
fi
ros_cov=$(/usr/bin/python3 -c "print(100 * $(json_field "$status" coverage))")
collisions=$(json_field "$status" collisions)
sim_frames=$(json_field "$status" frames)
phis_live=$(grep -c '^/rb5/chosen_phi ' "$work/live.txt" || true)
grep -q 'rb5: per frame' "$work/node_live.log" && grep 'rb5: per frame' "$work/node_live.log" | sed 's/^.*rb5: /rb5 node: /; s/\x1b\[[0-9;]*m//g'

# The same world, time and simulated planning computer (the simulator node drops and delays
# frames as rb5 explore's compute model does, with the same seed). Over 60 s the coverage depends
# on early choices, and the graph's timing (ROS scheduling on the wall clock) is one more source
# of them, so the graph is compared with the range rb5 explore spans over seeds 1-3.
# The three runs at once (they are independent; the graph is stopped by now).
explore_pids=()
for seed in 1 2 3; do
  "$RB5" explore --world "$WORLD" --seed "$seed" --max-time "$SIM_TIME_S" --quiet \
    --out "$work/explore$seed" >"$work/explore$seed.log" 2>&1 &
  explore_pids+=($!); pids+=($!)
done
explore_min=1000 explore_max=-1
for seed in 1 2 3; do
  wait "${explore_pids[$((seed - 1))]}" || fail "rb5 explore (seed $seed) failed"
  c=$(sed -n 's/.*coverage \([0-9.]*\) %.*/\1/p;T;q' "$work/explore$seed.log")
  [ -n "$c" ] || fail "no coverage in rb5 explore's output (seed $seed)"
  if [ "$seed" = 1 ]; then
    explore_steps=$(sed -n 's/.*planning \([0-9]*\) steps.*/\1/p;T;q' "$work/explore1.log")
  fi
  explore_min=$(/usr/bin/python3 -c "print(min($explore_min, $c))")
  explore_max=$(/usr/bin/python3 -c "print(max($explore_max, $c))")
done
phase_done "rb5 explore, seeds 1-3"
printf 'live ROS graph: %s, %s s simulated in %.1f s wall: coverage %.1f %% (rb5 explore seeds 1-3: %s-%s %%), collisions %s, %s phis chosen\n' \
  "$WORLD" "$SIM_TIME_S" "$(/usr/bin/python3 -c "print($t1 - $t0)")" "$ros_cov" "$explore_min" "$explore_max" "$collisions" "$phis_live"
[ "$collisions" = 0 ] || fail "$collisions collisions in the ROS graph"
# The simulated planning computer is rb5 explore's, seed for seed: the simulator (seed 1)
# publishes exactly the frames rb5 explore --seed 1 plans on (the rest fall in busy periods).
[ "$sim_frames" = "$explore_steps" ] ||
  fail "the simulator published $sim_frames frames; rb5 explore --seed 1 planned on $explore_steps"
# Within 3 points of that range, both ways: better is as wrong as worse (a set-up that differs).
/usr/bin/python3 -c "import sys; sys.exit(0 if $explore_min - 3.0 <= $ros_cov <= $explore_max + 3.0 else 1)" ||
  fail "ROS coverage $ros_cov % is more than 3 points outside rb5 explore's $explore_min-$explore_max % (seeds 1-3)"
[ "$phis_live" -ge "$PHIS" ] || fail "only $phis_live chosen path functions in the live run"

# 2. The replay: the bag into a fresh node, no simulator, up to 2 s (of ROS time) after the live
# run chose its PHIS-th phi (the decisions after that are not compared). The bag is played in
# lock-step (lock_step_play.py: each /clock held until the node has taken what came before it),
# so the node takes each message at the ROS time the live node took it however busy the machine.
phi_last_s=$(grep -m "$PHIS" '^/rb5/chosen_phi ' "$work/live.txt" | tail -n 1 | cut -d' ' -f2)
play_until_s=$(/usr/bin/python3 -c "print($phi_last_s + 2.0)")
"$CHECKER" "$work/replay.txt" __name:=checker_replay >"$work/checker_replay.log" 2>&1 &
checker=$!; pids+=("$checker")
"$NODE" "${node_args[@]}" "${lock_step[@]}" __name:=rb5 >"$work/node_replay.log" 2>&1 &
node=$!; pids+=("$node")
wait_linked /rb5/chosen_phi /checker_replay
"$here/lock_step_play.py" "$work/run.bag" "$play_until_s" >"$work/play.log" 2>&1 ||
  fail "lock_step_play.py failed: $(tail -n 3 "$work/play.log")"
sleep 1
stop "$node"; stop "$checker"
# grep -m, not a pipe into head: head's early exit would fail the pipeline (set -o pipefail).
grep -m "$PHIS" '^/rb5/chosen_phi ' "$work/live.txt" >"$work/phis_live.txt" || true
grep -m "$PHIS" '^/rb5/chosen_phi ' "$work/replay.txt" >"$work/phis_replay.txt" || true
if ! diff "$work/phis_live.txt" "$work/phis_replay.txt" >"$work/phis.diff"; then
  cat "$work/phis.diff" >&2
  fail "the replay's first $PHIS chosen path functions differ from the live run's"
fi
echo "replay (the bag up to $play_until_s s of ROS time, lock-step): the first $PHIS chosen path functions are the live run's (stamps and parameters)"
phase_done "replay"

# 3. The person. The explorer starts in a passage narrower than it plans through and asks for
# help; the simulator node's scripted person (rb5 explore's) takes over through
# rb5/teleop/request, drives with rb5/teleop/cmd_vel through the rb5 node (its /cmd_vel moves the body) and hands
# back; the explorer leaves Manual and the robot ends out of the passage (it ends at x = 4 m) in
# the hallway, 0 collisions. rb5 explore on the same world: the same help at 1.1 s (seeds 1-3).
person_world="$here/data/constriction.yaml"
# The person's take-over and drive are topics (rb5/teleop/request, rb5/teleop/cmd_vel): the bag
# holds them with the sensors and the simulator's tick manifests, for the replay below.
rosbag record -O "$work/person.bag" "${inputs[@]}" /clock /rb5_sim/tick /rb5/teleop/cmd_vel /rb5/teleop/request \
  __name:=record_person >"$work/record_person.log" 2>&1 &
record=$!; pids+=("$record")
"$CHECKER" "$work/person.txt" __name:=checker_person >"$work/checker_person.log" 2>&1 &
checker=$!; pids+=("$checker")
person_args=(_min_planning_interval_s:=0.3 _frame_age_limit_s:=2.0 _boundary:="$(boundary_of "$person_world")")
"$NODE" "${person_args[@]}" "${lock_step[@]}" __name:=rb5 >"$work/node_person.log" 2>&1 &
node=$!; pids+=("$node")
wait_linked /rb5/events /checker_person
wait_linked /rb5/chosen_phi /checker_person
# Two on the depth topic and /tf: the rb5 node and the recorder.
"$SIM" _world:="$person_world" _seed:=1 _max_time_s:="$PERSON_TIME_S" \
  _realtime_factor:="$PERSON_FACTOR" _wait_for_subscribers:=2 "${lock_step[@]}" __name:=rb5_sim \
  >"$work/sim_person.log" 2>&1 &
sim=$!; pids+=("$sim")
wait "$sim" || fail "rb5_sim_node (person) failed"
sleep 1
stop "$node"; stop "$record"; stop "$checker"
status=$(grep '^/rb5_sim/status ' "$work/person.txt" | tail -n 1 | cut -d' ' -f2- || true)
[ -n "$status" ] || fail "no /rb5_sim/status from the simulator (person)"
events=$(grep '^/rb5/events ' "$work/person.txt" | cut -d' ' -f2- || true)
count_events() { printf '%s\n' "$events" | /usr/bin/python3 -c "import json, sys; want = json.loads(sys.argv[1]); print(sum(1 for l in sys.stdin if l.strip() and all(json.loads(l).get(k) == v for k, v in want.items())))" "$1"; }
help_events=$(count_events '{"event": "help_request"}')
take_overs=$(count_events '{"event": "ros_teleop", "requested": "take_over", "ack": "accepted"}')
hand_backs=$(count_events '{"event": "ros_teleop", "requested": "hand_back", "ack": "accepted"}')
to_manual=$(count_events '{"event": "explorer_state", "to": "manual"}')
from_manual=$(count_events '{"event": "explorer_state", "from": "manual"}')
person_x=$(json_field "$status" pose_true.x_m)
printf 'person: %s s of the constriction world: help requests %s, take-overs %s, hand-backs %s, explorer to / from Manual %s / %s, interventions %s, coverage %.1f %%, true x %.2f m, collisions %s\n' \
  "$PERSON_TIME_S" "$help_events" "$take_overs" "$hand_backs" "$to_manual" "$from_manual" \
  "$(json_field "$status" interventions)" "$(/usr/bin/python3 -c "print(100 * $(json_field "$status" coverage))")" \
  "$person_x" "$(json_field "$status" collisions)"
[ "$help_events" -ge 1 ] || fail "the explorer never asked for help in front of the constriction"
[ "$take_overs" -ge 1 ] && [ "$to_manual" -ge 1 ] || fail "the person's take-over did not put the explorer into Manual"
[ "$hand_backs" -ge 1 ] && [ "$from_manual" -ge 1 ] || fail "no hand-back out of Manual"
[ "$(json_field "$status" collisions)" = 0 ] || fail "collisions in the person run"
/usr/bin/python3 -c "import sys; sys.exit(0 if $person_x > 4.5 else 1)" ||
  fail "the robot ended at x = $person_x m, not out of the passage (0-4 m)"
phase_done "person"

# 3b. The person's run replayed: the bag (sensors, /clock and the person's teleop topics) into a
# fresh node, no simulator: the same chosen path functions as the live run, all of them, across
# the take-over and the hand-back (at least 3 chosen after the hand-back).
"$CHECKER" "$work/person_replay.txt" __name:=checker_person_replay >"$work/checker_person_replay.log" 2>&1 &
checker=$!; pids+=("$checker")
"$NODE" "${person_args[@]}" "${lock_step[@]}" __name:=rb5 >"$work/node_person_replay.log" 2>&1 &
node=$!; pids+=("$node")
wait_linked /rb5/chosen_phi /checker_person_replay
wait_linked /rb5/events /checker_person_replay
"$here/lock_step_play.py" "$work/person.bag" >"$work/play_person.log" 2>&1 ||
  fail "lock_step_play.py (person) failed: $(tail -n 3 "$work/play_person.log")"
sleep 1
stop "$node"; stop "$checker"
grep '^/rb5/chosen_phi ' "$work/person.txt" >"$work/person_phis_live.txt" || true
grep '^/rb5/chosen_phi ' "$work/person_replay.txt" >"$work/person_phis_replay.txt" || true
hand_back_s=$(grep '^/rb5/events ' "$work/person.txt" | cut -d' ' -f2- | /usr/bin/python3 -c "import json, sys
t = [e['t_s'] for e in map(json.loads, sys.stdin) if e.get('event') == 'ros_teleop' and e.get('requested') == 'hand_back']
print(t[0] if t else 1e300)")
phis_after=$(awk -v t="$hand_back_s" '$2 > t {n++} END {print n + 0}' "$work/person_phis_live.txt")
replay_events=$(grep '^/rb5/events ' "$work/person_replay.txt" | cut -d' ' -f2- || true)
replay_take_overs=$(printf '%s\n' "$replay_events" | grep -c '"requested":"take_over"' || true)
replay_hand_backs=$(printf '%s\n' "$replay_events" | grep -c '"requested":"hand_back"' || true)
echo "person replay: $(wc -l <"$work/person_phis_live.txt") chosen path functions live ($phis_after after the hand-back at $hand_back_s s), $(wc -l <"$work/person_phis_replay.txt") replayed; take-overs / hand-backs replayed $replay_take_overs / $replay_hand_backs"
[ "$replay_take_overs" -ge 1 ] && [ "$replay_hand_backs" -ge 1 ] || fail "the replay did not take over and hand back"
[ "$phis_after" -ge 3 ] || fail "only $phis_after path functions chosen after the hand-back"
if ! diff "$work/person_phis_live.txt" "$work/person_phis_replay.txt" >"$work/person_phis.diff"; then
  cat "$work/person_phis.diff" >&2
  fail "the replay of the person's run chose other path functions than the live run"
fi
phase_done "person replay"

# 4. Bad messages into a fresh node on the wall clock (state and diagnostics at 4 Hz).
master_call 'p.setParam("/t", "/use_sim_time", False)' >/dev/null
"$NODE" _frame_age_limit_s:=0.5 _state_period_s:=0.25 _diagnostics_period_s:=0.25 __name:=rb5 \
  >"$work/node_bad.log" 2>&1 &
node=$!; pids+=("$node")
"$BAD" 0.25 >"$work/bad.txt" 2>"$work/bad.log" || { cat "$work/bad.txt"; fail "bad-message cases"; }
cat "$work/bad.txt"
kill -0 "$node" 2>/dev/null || fail "the rb5 node died on bad messages"
for text in "encoding 'rgb8'" "empty image" "camera_info is 32x24" "no tf map -> base_link" \
  "is not after the previous" "map -> odom jumped 5.00 m" "rtabmap/info: loop closure (loop closure id 4" \
  "no loopClosureId / loop_closure_id"; do
  grep -q "$text" "$work/node_bad.log" || fail "no ROS warning naming '$text' in the node's log"
done
stop "$node"
phase_done "bad messages"
echo "PASS ($SECONDS s)"
