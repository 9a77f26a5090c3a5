# The robot starts in a passage 0.90 m wide and 4 m long (the constriction of hallway-tunnel's
# tunnel entrance, longer): wider than the robot (0.762 m) but narrower than the planner's width
# + 2 x safety margin, so the explorer finds no feasible path at once and asks for help; a
# careful person drives it out into the hallway 2.4 m wide that the passage opens into, 9 m long,
# where the explorer goes on alone. For ros_graph_test.sh: a help request within seconds,
# answered by the simulator node's scripted person.
rb5_world: 1
name: constriction
resolution_m: 0.05
wall_height_m: 2.5
start: {x_m: 0.8, y_m: 0.45, yaw_deg: 0}
boundary: [[-0.1, -0.1], [4.0, -0.1], [4.0, -0.85], [13.1, -0.85], [13.1, 1.75], [4.0, 1.75],
           [4.0, 1.0], [-0.1, 1.0]]
walls:
  # the passage (0.90 m clear between y = 0 and 0.9), closed behind the start
  - polyline: [[4.0, -0.05], [-0.05, -0.05], [-0.05, 0.95], [4.0, 0.95]]
    thickness_m: 0.1
  # the hallway (2.4 m clear between y = -0.75 and 1.65), closed at its far end
  - polyline: [[4.0, -0.05], [4.0, -0.8], [13.05, -0.8], [13.05, 1.7], [4.0, 1.7], [4.0, 0.95]]
    thickness_m: 0.1
