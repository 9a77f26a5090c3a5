# A short corridor (2.2 m clear) ending in a wall with a slot 0.85 m clear: wider than the robot
# (0.762 m), narrower than the planner's width + 2 x safety margin (0.962 m by default), so the
# robot sees the room beyond through it, cannot go on, recovers and asks for help within a minute
# of simulated time (tests/station/station_robot_sim_test.cpp). Units: metres, degrees.
rb5_world: 1
name: slot-dead-end
resolution_m: 0.05
wall_height_m: 2.5
start: {x_m: 6.5, y_m: 5.2, yaw_deg: 0}
boundary: [[0, 0], [16.2, 0], [16.2, 10.4], [0, 10.4]]
walls:
  # the corridor: closed behind the start, open at x = 9 but for the slot
  - polyline: [[9.0, 6.4], [0, 6.4], [0, 4.0], [9.0, 4.0]]
    thickness_m: 0.2
  # the wall with the slot (centre lines 1.05 m apart: 0.85 m clear) and the room beyond it
  - polyline: [[9.0, 5.725], [9.0, 10.3], [16.1, 10.3], [16.1, 0.1], [9.0, 0.1], [9.0, 4.675]]
    thickness_m: 0.2
