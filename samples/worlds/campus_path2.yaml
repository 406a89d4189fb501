# Outdoor-like route "path 2", about 125 m: along a long facade, across an open lawn, a zig-zag between
# two buildings; wide open spaces where the nearest texture is far, five turns.
# Scenarios: static, dynamic (the default as written: a jogger crosses the first leg as the robot comes
# near and stands on it for 4 s; on the leg west between the buildings a cart comes from the side as the
# robot comes near, stands in the path for 15 s and goes on across), parked_cart (no agents; a cart-sized
# box stands on the path for good: only a detour gets past it).
name: campus_path2
seed: 31
textures:
  facade: {kind: bricks, seed: 21, colour: [170, 110, 85], tile_m: 5.0}
  facade_b: {kind: posters, seed: 22, colour: [200, 195, 185], tile_m: 9.0}
  glass: {kind: tiles, seed: 23, colour: [110, 130, 150], tile_m: 7.0}
  tree: {kind: foliage, seed: 24, colour: [70, 130, 60], tile_m: 2.0}
  hedge: {kind: foliage, seed: 25, colour: [55, 105, 55], tile_m: 1.5}
  lawn: {kind: foliage, seed: 26, colour: [80, 140, 80], tile_m: 4.0}
  path: {kind: stones, seed: 27, colour: [150, 145, 140], tile_m: 3.0}
  person: {kind: foliage, seed: 28, colour: [200, 170, 60], tile_m: 1.0}
floor: {texture: path}
sky: {colour: [180, 205, 240]}
walls:
  - {polyline: [[-5, -8], [60, -8]], height: 10, texture: facade}
  - {polyline: [[60, -8], [60, 40]], height: 8, texture: facade_b}
  - {polyline: [[60, 40], [-5, 40], [-5, -8]], height: 12, texture: glass}
  - {polyline: [[20, 12], [30, 12], [30, 28], [20, 28], [20, 12]], height: 9, texture: facade_b}
  - {polyline: [[40, 18], [50, 18], [50, 32], [40, 32], [40, 18]], height: 7, texture: facade}
boxes:
  - {centre: [10, 4], size: [10, 1.2], height: 0.9, texture: hedge}
  - {centre: [35, 6], size: [1.2, 6], height: 0.9, texture: hedge}
pillars:
  - {centre: [5, -3], radius: 0.45, height: 7, texture: tree}
  - {centre: [17, -3], radius: 0.45, height: 7, texture: tree}
  - {centre: [29, -3], radius: 0.45, height: 7, texture: tree}
  - {centre: [41, -3], radius: 0.45, height: 7, texture: tree}
  - {centre: [54, 4], radius: 0.45, height: 7, texture: tree}
  - {centre: [38, 24], radius: 0.45, height: 7, texture: tree}
  - {centre: [12, 20], radius: 0.45, height: 7, texture: tree}
teach_path: [[0, 0], [52, 0], [52, 12], [35, 12], [35, 34], [10, 34], [10, 26]]
agents:
  - name: jogger
    shape: cylinder
    radius: 0.3
    height: 1.8
    texture: person
    waypoints: [[44, 6], [44, 0], [44, -5]]
    speed: 1.4
    pause_s: 4.0
    # The robot on the first leg (y = 0) is never nearer (44, 6) than 6 m; at 7 m it is 3.6 m before x = 44,
    # and the jogger reaches the path 4.3 s later and stands there for 4 s, 1 to 2 m ahead of the robot.
    start_when_robot_within: 7.0
  - name: cart
    shape: box
    radius: 0.5
    height: 1.2
    texture: hedge
    # Off the path to the north, onto it at x = 22 (5 s at 0.7 m/s after the robot comes within 8 m, when
    # the robot is about 5 m before it), 15 s standing there, then on across to the south.
    waypoints: [[22, 37.5], [22, 34], [22, 30.5]]
    speed: 0.7
    pause_s: 15.0
    start_when_robot_within: 8.0
robot: {radius: 0.35, max_speed: 0.9, max_turn_rate: 1.0, max_accel: 0.8, max_turn_accel: 2.5}
camera: {width: 640, height: 480, fx: 500, rate_hz: 15, noise_sigma: 2.5, mount: {x: 0.25, z: 1.1}}
lidar: {beams: 360, fov_deg: 360, range_min: 0.1, range_max: 20, rate_hz: 10, noise_sigma: 0.02, dropout: 0.02, mount: {z: 0.4}}
base: {latency_s: 0.05, slip_sigma: 0.03, odom_scale_error: 0.015, odom_heading_drift: 0.004}
scenarios:
  static: {agents: false}
  dynamic: {}
  parked_cart: {agents: false, add_boxes: [{centre: [16, 34], size: [1.0, 1.0], height: 1.2, texture: hedge}]}
