#!/usr/bin/python3
"""Plays a rosbag of rb5_sim_node's topics into an rb5 node in lock-step (docs/ros.md).

`rosbag play` sends each message at its recorded time: a node starved for longer than the gap
between a frame and the next /clock takes the frame at another ROS time than the live node did,
and may decide otherwise. This player holds the clock instead, as rb5_sim_node ~lock_step does:
before each /clock it waits until the node's rb5/lock_step says it has taken every frame, teleop
message and tf published so far, and after it until the node has stepped at that time. So the
node takes each message at the ROS time the live node took it, however slow the machine is.

Usage: lock_step_play.py BAG [UNTIL_S] [NODE]
  UNTIL_S: stop after the /clock reaches this ROS time (default: the whole bag);
  NODE: the rb5 node's name (default /rb5), started with _lock_step:=true.
"""
import json
import sys
import time

import rosbag
import rospy
from std_msgs.msg import String

TIMEOUT_S = 60.0  # wall clock, against a node that died; never reached by a live one
START_S = 1.0  # rb5_sim_node's clock before its first tick (kStartTimeS)


def main():
    bag = rosbag.Bag(sys.argv[1])
    until_s = float(sys.argv[2]) if len(sys.argv) > 2 else float("inf")
    node = sys.argv[3] if len(sys.argv) > 3 else "/rb5"
    rospy.init_node("lock_step_play", disable_signals=True)
    ack = [None]
    rospy.Subscriber(node + "/lock_step", String, lambda m: ack.__setitem__(0, json.loads(m.data)))
    topics = bag.get_type_and_topic_info().topics
    # The bag's own message classes (from the definitions it stores: tf2_msgs and rosgraph_msgs
    # need not be installed for Python).
    pubs = {}
    for t in topics:
        _, first, _ = next(bag.read_messages(topics=[t]))
        pubs[t] = rospy.Publisher(t, type(first), queue_size=1000,
                                  latch=t in ("/tf_static", "/camera/depth/camera_info"))
    teleop = [t for t in topics if "/teleop/" in t]

    def wait(what, ready):
        deadline = time.monotonic() + TIMEOUT_S
        while not (ack[0] is not None and ready(ack[0])):
            if time.monotonic() > deadline:
                sys.exit("lock_step_play: the node did not confirm %s within %.0f s" % (what, TIMEOUT_S))
            time.sleep(0.0005)

    def wait_connections(names):
        for t in names:
            wait("a connection on " + t, lambda a, t=t: pubs[t].get_num_connections() > 0)

    # A tick's order is rebuilt from the bag: tf up to a time goes out before that time's /clock,
    # the frames, camera_info and teleop messages received at that time after it (the simulator
    # publishes them after the node has stepped on the clock). Their time is the /clock received
    # before them when the recorder ran on the wall clock; when it ran on the simulated one
    # (rosbag record reads /use_sim_time), its receive time, as the bag's order among messages
    # of one time is not the order they came in.
    recorded = list(bag.read_messages())
    first_clock = next((m, t) for topic, m, t in recorded if topic == "/clock")
    sim_stamped = abs(first_clock[1].to_sec() - first_clock[0].clock.to_sec()) < 1e3
    keyed, clock_s = [], -1e300
    for index, (topic, msg, t) in enumerate(recorded):
        if topic == "/clock":
            clock_s = msg.clock.to_sec()
            key = (clock_s, 1)
        elif topic == "/tf":
            key = (max(x.header.stamp.to_sec() for x in msg.transforms), 0)
        else:
            key = (t.to_sec() if sim_stamped else clock_s, 2)
        keyed.append((key, index, (topic, msg, t)))
    messages = [m for _, _, m in sorted(keyed, key=lambda k: (k[0], k[1]))]
    # The node needs ROS time (the clock at START_S), camera_info and tf_static (latched) to set
    # up; then it runs (its first rb5/lock_step) and subscribes to the rest.
    for latched in ("/tf_static", "/camera/depth/camera_info"):
        first = next((m for t, m, _ in messages if t == latched), None)
        if first is not None:
            pubs[latched].publish(first)
    clock0 = next(m for t, m, _ in messages if t == "/clock")
    deadline = time.monotonic() + TIMEOUT_S
    while ack[0] is None:
        if time.monotonic() > deadline:
            sys.exit("lock_step_play: the node did not start (no %s/lock_step)" % node)
        pubs["/clock"].publish(clock0)
        time.sleep(0.05)
    wait_connections(pubs)
    sent = {"frames": 0, "teleop": 0, "tf_s": -1e300}
    for topic, msg, _ in messages:
        if topic == "/clock":
            c = msg.clock.to_sec()
            if c > until_s:
                break
            if c > START_S + 1e-6:
                wait("the inputs before %.3f s" % c,
                     lambda a: a["frames_in"] >= sent["frames"] and a["teleop_in"] >= sent["teleop"]
                     and a["tf_s"] >= sent["tf_s"] - 1e-6)
                pubs[topic].publish(msg)
                wait("a step at %.3f s" % c, lambda a: a["t_s"] >= c - 1e-6)
            continue
        if topic.endswith("image_rect_raw"):
            sent["frames"] += 1
        elif topic in teleop:
            sent["teleop"] += 1
        elif topic == "/tf":
            sent["tf_s"] = max([sent["tf_s"]] + [t.header.stamp.to_sec() for t in msg.transforms])
        pubs[topic].publish(msg)
    wait("the last inputs", lambda a: a["frames_in"] >= sent["frames"] and a["teleop_in"] >= sent["teleop"])
    print("lock_step_play: %d frames, %d teleop messages" % (sent["frames"], sent["teleop"]))


if __name__ == "__main__":
    main()
