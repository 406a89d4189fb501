# Outdoor-like route "path 1", about 100 m: a campus square and a street between buildings, open spaces,
# far and sparse texture (facades 8 to 20 m away), four turns.
# Scenarios: static, dynamic (people walk into the path and stop in it; the default as written), evening.
name: campus_path1
seed: 21
textures:
  facade: {kind: posters, seed: 11, colour: [185, 175, 160], tile_m: 8.0}
  facade_b: {kind: bricks, seed: 12, colour: [150, 95, 75], tile_m: 4.0}
  glass: {kind: tiles, seed: 13, colour: [120, 140, 160], tile_m: 6.0}
  tree: {kind: foliage, seed: 14, colour: [60, 120, 50], tile_m: 2.0}
  hedge: {kind: foliage, seed: 15, colour: [50, 110, 60], tile_m: 1.5}
  pavement: {kind: stones, seed: 16, colour: [140, 140, 135], tile_m: 3.0}
  person: {kind: foliage, seed: 17, colour: [180, 60, 60], tile_m: 1.0}
  person_b: {kind: posters, seed: 18, colour: [40, 60, 150], tile_m: 1.0}
floor: {texture: pavement}
sky: {colour: [170, 200, 235]}
walls:
  - {polyline: [[-12, -10], [40, -10]], height: 9, texture: facade}
  - {polyline: [[40, -10], [40, 30]], height: 12, texture: glass}
  - {polyline: [[40, 30], [-12, 30]], height: 8, texture: facade_b}
  - {polyline: [[-12, 30], [-12, -10]], height: 10, texture: facade}
  - {polyline: [[8, 6], [26, 6], [26, 16], [8, 16], [8, 6]], height: 7, texture: facade_b}
boxes:
  - {centre: [2, 3], size: [6, 1.0], height: 1.0, texture: hedge}
  - {centre: [33, 22], size: [1.0, 6], height: 1.0, texture: hedge}
  - {centre: [17, 24], size: [8, 1.0], height: 1.0, texture: hedge}
pillars:
  - {centre: [-4, 3], radius: 0.4, height: 6, texture: tree}
  - {centre: [6, -4], radius: 0.4, height: 6, texture: tree}
  - {centre: [18, -4], radius: 0.4, height: 6, texture: tree}
  - {centre: [30, -4], radius: 0.4, height: 6, texture: tree}
  - {centre: [34, 8], radius: 0.4, height: 6, texture: tree}
  - {centre: [28, 26], radius: 0.4, height: 6, texture: tree}
  - {centre: [2, 22], radius: 0.4, height: 6, texture: tree}
teach_path: [[-6, 0], [31, 0], [31, 20], [3, 20], [3, 8]]
agents:
  - name: walker
    shape: cylinder
    radius: 0.3
    height: 1.75
    texture: person
    waypoints: [[14, -5], [14, 0], [14, 4]]
    speed: 1.1
    pause_s: 15.0                  # stands in the path while the robot comes up to it
    start_when_robot_within: 7.0
  - name: stroller
    shape: cylinder
    radius: 0.3
    height: 1.7
    texture: person_b
    waypoints: [[24, 25], [24, 20], [24, 17]]
    speed: 0.9
    pause_s: 4.0
    start_when_robot_within: 8.0
robot: {radius: 0.35, max_speed: 0.9, max_turn_rate: 1.0, max_accel: 0.8, max_turn_accel: 2.5}
camera: {width: 640, height: 480, fx: 500, rate_hz: 15, noise_sigma: 2.5, mount: {x: 0.25, z: 1.1}}
lidar: {beams: 360, fov_deg: 360, range_min: 0.1, range_max: 20, rate_hz: 10, noise_sigma: 0.02, dropout: 0.02, mount: {z: 0.4}}
base: {latency_s: 0.05, slip_sigma: 0.03, odom_scale_error: 0.015, odom_heading_drift: 0.004}
scenarios:
  static: {agents: false}
  # Repeat scenarios with an obstacle that was not there when the route was taught (add_boxes may stand
  # on the teach path): a 0.7 m box on the first leg, with room to go round it, and the same box between
  # two hedges that leave no way round for this robot.
  box: {agents: false, add_boxes: [{centre: [12, 0], size: [0.7, 0.7], height: 1.0, texture: hedge}]}
  box_narrow:
    agents: false
    add_boxes:
      - {centre: [12, 0], size: [0.7, 0.7], height: 1.0, texture: hedge}
      - {centre: [12, 1.0], size: [3.0, 0.9], height: 1.0, texture: hedge}
      - {centre: [12, -1.0], size: [3.0, 0.9], height: 1.0, texture: hedge}
  dynamic: {}
  evening: {agents: false, lighting: {gain: 0.5, gamma: 1.35}, camera_noise_sigma: 4.0}
