# The paper's unstructured experiment (Fig. 6): a hallway (2.0 m clear, about 49 m in two
# stretches) joined to a narrower underground tunnel (1.6 m clear, about 45 m, open at the far
# end), about 100 m in total. A wheel-like obstacle 0.42 m wide stands near the left edge of the
# first stretch. At the tunnel entrance a constriction 0.90 m wide and 0.8 m long: wider than the
# robot (0.762 m) but narrower than the planner's width + 2 x safety margin (0.962 m by default),
# so the planner refuses it and a careful person drives through. Reaching the far end (the goal)
# ends the run. Units: metres, degrees.
rb5_world: 1
name: hallway-tunnel
resolution_m: 0.05
wall_height_m: 2.5
start: {x_m: 1.2, y_m: 1.1, yaw_deg: 0}
goal: {x_m: 46.0, y_m: 50.9, radius_m: 1.0}
# Q's boundary V: the hallway and the tunnel (outer wall faces), 1 m past the open end.
boundary: [[-0.1, -0.1], [27.3, -0.1], [27.3, 25.8], [27.1, 25.8], [27.1, 49.9], [48.0, 49.9],
           [48.0, 51.9], [25.1, 51.9], [25.1, 25.8], [24.9, 25.8], [24.9, 2.3], [-0.1, 2.3]]
walls:
  # hallway: first stretch along +x, then north
  - polyline: [[0, 2.2], [0, 0], [27.2, 0], [27.2, 25.0]]
    thickness_m: 0.2
  - polyline: [[0, 2.2], [25.0, 2.2], [25.0, 25.0]]
    thickness_m: 0.2
  # tunnel entrance: the constriction (0.90 m between x = 25.65 and 26.55)
  - box: {centre: [25.325, 25.4], size: [0.65, 0.8]}
  - box: {centre: [26.925, 25.4], size: [0.75, 0.8]}
  # tunnel: north, then east, open at x = 47
  - polyline: [[25.2, 25.8], [25.2, 51.8], [47.0, 51.8]]
    thickness_m: 0.2
  - polyline: [[27.0, 25.8], [27.0, 50.0], [47.0, 50.0]]
    thickness_m: 0.2
obstacles:
  - name: wheel
    circle: {centre: [8.0, 1.8], radius_m: 0.21}
    height_m: 0.5
  - name: cable protector (driven over)
    box: {centre: [15.0, 1.1], size: [0.3, 2.0]}
    height_m: 0.05
