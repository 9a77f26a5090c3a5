# The paper's structured indoor experiment (Fig. 5): a university hallway of four connected
# corridors, about 80 m in a closed circuit (centre line 24 m x 16 m), with a door-like obstacle
# (an open door leaf in a door frame) sticking into the top corridor. Corridors are 2.0 m clear
# (2.2 m between wall centre lines); walls 0.2 m thick, 2.5 m high. Units: metres, degrees.
rb5_world: 1
name: hallway-loop
resolution_m: 0.05
wall_height_m: 2.5
start: {x_m: 1.1, y_m: 3.0, yaw_deg: 90}
boundary: [[0, 0], [26.2, 0], [26.2, 18.2], [0, 18.2]]
walls:
  - polyline: [[0, 0], [26.2, 0], [26.2, 18.2], [0, 18.2]]
    closed: true
    thickness_m: 0.2
  - polyline: [[2.2, 2.2], [24.0, 2.2], [24.0, 16.0], [2.2, 16.0]]
    closed: true
    thickness_m: 0.2
obstacles:
  - name: door frame
    box: {centre: [12.0, 17.975], size: [1.6, 0.25]}
    height_m: 2.5
  - name: door
    box: {centre: [12.775, 17.55], size: [0.05, 0.6]}
    height_m: 2.0
  - name: doormat (driven over)
    box: {centre: [12.0, 1.1], size: [1.0, 1.4]}
    height_m: 0.02
