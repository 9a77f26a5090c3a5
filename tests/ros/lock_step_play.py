#!/usr/bin/python3
"""Plays a rosbag of a lock-step rb5_sim_node run into an rb5 node in lock-step (docs/ros.md).

`rosbag play` sends each message at its recorded time: a node starved for longer than the gap
between a frame and the next /clock takes the frame at another ROS time than the live node did,
and may decide otherwise. This player holds the clock instead, as rb5_sim_node ~lock_step does,
tick by tick: the tick's tf, wait until the node's rb5/lock_step shows it; the /clock, wait until
the node has stepped at that time; the frames and teleop messages the simulator published in that
tick, wait until the node has taken them. Which messages a tick published comes from the
simulator's /rb5_sim/tick in the bag (cumulative counts), not from the bag's receive times:
rosbag record stamps messages on its own clock, which lags the graph's under load. Each topic's
own order is kept (one connection each).

Usage: lock_step_play.py BAG [UNTIL_S] [NODE]
  UNTIL_S: stop after the /clock reaches this ROS time (default: the whole bag);
  NODE: the rb5 node's name (default /rb5), started with _lock_step:=true.
"""
import json
import os
import sys
import time

import rosbag
import rospy
from std_msgs.msg import String

# Wall clock, against a node that died; never reached by a live one.
TIMEOUT_S = float(os.environ.get("LOCK_STEP_PLAY_TIMEOUT_S", "60"))
START_S = 1.0  # rb5_sim_node's clock before its first tick (kStartTimeS)
IMAGE = "/camera/depth/image_rect_raw"
INFO = "/camera/depth/camera_info"


def main():
    bag = rosbag.Bag(sys.argv[1])
    until_s = float(sys.argv[2]) if len(sys.argv) > 2 else float("inf")
    node = sys.argv[3] if len(sys.argv) > 3 else "/rb5"
    rospy.init_node("lock_step_play", disable_signals=True)
    ack = [None]
    rospy.Subscriber(node + "/lock_step", String, lambda m: ack.__setitem__(0, json.loads(m.data)))

    queues, clocks, ticks = {}, [], {}
    for topic, msg, _ in bag.read_messages():
        if topic == "/clock":
            c = msg.clock.to_sec()
            if c > START_S + 1e-6 and (not clocks or c > clocks[-1]):
                clocks.append(c)
        elif topic == "/rb5_sim/tick":
            m = json.loads(msg.data)
            ticks[round(m["t_s"], 6)] = m
        else:
            queues.setdefault(topic, []).append(msg)
    if not ticks:
        sys.exit("lock_step_play: %s has no /rb5_sim/tick (record it from rb5_sim_node "
                 "~lock_step)" % sys.argv[1])
    teleop = {"teleop_cmd_vel": node + "/teleop/cmd_vel", "teleop_request": node + "/teleop/request"}
    # The bag's own message classes (from the definitions it stores: tf2_msgs and rosgraph_msgs
    # need not be installed for Python).
    pubs = {}
    for t, msgs in list(queues.items()) + [("/clock", [None])]:
        cls = type(msgs[0]) if msgs[0] is not None else None
        if t == "/clock":
            _, first, _ = next(bag.read_messages(topics=["/clock"]))
            cls = type(first)
        pubs[t] = rospy.Publisher(t, cls, queue_size=1000, latch=t in ("/tf_static", INFO))
    clock_cls = pubs["/clock"].data_class
    sent = {"frames": 0, "teleop": 0, "tf_s": -1e300}

    def wait(what, ready):
        deadline = time.monotonic() + TIMEOUT_S
        while not (ack[0] is not None and ready(ack[0])):
            if time.monotonic() > deadline:
                sys.exit("lock_step_play: the node did not confirm %s within %.0f s (sent %s, its "
                         "last rb5/lock_step %s)" % (what, TIMEOUT_S, sent, ack[0]))
            time.sleep(0.0005)

    def clock_msg(t_s):
        m = clock_cls()
        m.clock = rospy.Time.from_sec(t_s)
        return m

    # The node needs ROS time (the clock at START_S), camera_info and tf_static (latched) to set
    # up; then it runs (its first rb5/lock_step) and subscribes to the rest.
    for latched in ("/tf_static", INFO):
        if queues.get(latched):
            pubs[latched].publish(queues[latched][0])
    deadline = time.monotonic() + TIMEOUT_S
    while ack[0] is None:
        if time.monotonic() > deadline:
            sys.exit("lock_step_play: the node did not start (no %s/lock_step)" % node)
        pubs["/clock"].publish(clock_msg(START_S))
        time.sleep(0.05)
    for t in pubs:
        wait("a connection on " + t, lambda a, t=t: pubs[t].get_num_connections() > 0)

    pos = {t: 0 for t in queues}
    if "/tf_static" in pos:
        pos["/tf_static"] = 1
    info_stamps = [m.header.stamp.to_sec() for m in queues.get(INFO, [])]
    pos[INFO] = 1 if INFO in queues else 0
    counts = {"frames": 0, "teleop_cmd_vel": 0, "teleop_request": 0}
    for c in clocks:
        if c > until_s:
            break
        tf = queues.get("/tf", [])
        while pos.get("/tf", 0) < len(tf) and min(
                x.header.stamp.to_sec() for x in tf[pos["/tf"]].transforms) <= c + 1e-6:
            m = tf[pos["/tf"]]
            pubs["/tf"].publish(m)
            sent["tf_s"] = max([sent["tf_s"]] + [x.header.stamp.to_sec() for x in m.transforms])
            pos["/tf"] += 1
        wait("the tf up to %.3f s" % c, lambda a: a["tf_s"] >= sent["tf_s"] - 1e-6)
        pubs["/clock"].publish(clock_msg(c))
        wait("a step at %.3f s" % c, lambda a: a["t_s"] >= c - 1e-6)
        counts = ticks.get(round(c, 6), counts)  # a tick's manifest lost: nothing new in it
        images = queues.get(IMAGE, [])
        while sent["frames"] < counts["frames"] and pos.get(IMAGE, 0) < len(images):
            image = images[pos[IMAGE]]
            stamp_s = image.header.stamp.to_sec()
            while pos[INFO] < len(info_stamps) and info_stamps[pos[INFO]] <= stamp_s + 1e-9:
                pubs[INFO].publish(queues[INFO][pos[INFO]])
                pos[INFO] += 1
            pubs[IMAGE].publish(image)
            pos[IMAGE] += 1
            sent["frames"] += 1
        # A request before the tick's Twist, taken before it, as the simulator sends them.
        for key in ("teleop_request", "teleop_cmd_vel"):
            topic, msgs = teleop[key], queues.get(teleop[key], [])
            while pos.get(topic, 0) < min(counts[key], len(msgs)):
                pubs[topic].publish(msgs[pos[topic]])
                pos[topic] += 1
                sent["teleop"] += 1
            wait("the %s of %.3f s" % (key, c), lambda a: a["teleop_in"] >= sent["teleop"])
        wait("the frames and teleop of %.3f s" % c,
             lambda a: a["frames_in"] >= sent["frames"] and a["teleop_in"] >= sent["teleop"])
    print("lock_step_play: %d ticks, %d frames, %d teleop messages" %
          (len([c for c in clocks if c <= until_s]), sent["frames"], sent["teleop"]))


if __name__ == "__main__":
    main()
