# Outdoor-like route "loop", about 90 m: round two building blocks and a hedge with eight tight 90 degree
# turns 6 to 18 m apart, lanes 6 m from each other, ending 3 m from where it began (a place seen at the
# start and again at the end; issue 12's extended rows). Scenarios: static, dynamic (people step into
# the path at two turns), evening.
name: campus_loop
seed: 51
textures:
  facade: {kind: posters, seed: 61, colour: [185, 175, 160], tile_m: 8.0}
  facade_b: {kind: bricks, seed: 62, colour: [150, 95, 75], tile_m: 4.0}
  glass: {kind: tiles, seed: 63, colour: [120, 140, 160], tile_m: 6.0}
  tree: {kind: foliage, seed: 64, colour: [60, 120, 50], tile_m: 2.0}
  hedge: {kind: foliage, seed: 65, colour: [50, 110, 60], tile_m: 1.5}
  pavement: {kind: stones, seed: 66, colour: [140, 140, 135], tile_m: 3.0}
  person: {kind: foliage, seed: 67, colour: [180, 60, 60], tile_m: 1.0}
  person_b: {kind: posters, seed: 68, colour: [40, 60, 150], tile_m: 1.0}
floor: {texture: pavement}
sky: {colour: [170, 200, 235]}
walls:
  - {polyline: [[-6, -6], [26, -6]], height: 9, texture: facade}
  - {polyline: [[26, -6], [26, 26]], height: 12, texture: glass}
  - {polyline: [[26, 26], [-6, 26]], height: 8, texture: facade_b}
  - {polyline: [[-6, 26], [-6, -6]], height: 10, texture: facade}
  - {polyline: [[3, 3], [14, 3], [14, 5.5], [3, 5.5], [3, 3]], height: 6, texture: facade_b}
  - {polyline: [[3, 16.5], [15, 16.5], [15, 18], [3, 18], [3, 16.5]], height: 5, texture: glass}
boxes:
  - {centre: [16, 11], size: [8, 3], height: 1.0, texture: hedge}
pillars:
  - {centre: [-3, 10], radius: 0.4, height: 6, texture: tree}
  - {centre: [22, 4], radius: 0.4, height: 6, texture: tree}
  - {centre: [22, 17], radius: 0.4, height: 6, texture: tree}
  - {centre: [7, 11], radius: 0.4, height: 6, texture: tree}
teach_path: [[0, 0], [18, 0], [18, 8], [10, 8], [10, 14], [18, 14], [18, 20], [0, 20], [0, 3]]
agents:
  - name: walker
    shape: cylinder
    radius: 0.3
    height: 1.75
    texture: person
    waypoints: [[21, 1], [18, 1], [15, 1]]
    speed: 1.0
    pause_s: 8.0
    start_when_robot_within: 6.0
  - name: stroller
    shape: cylinder
    radius: 0.3
    height: 1.7
    texture: person_b
    waypoints: [[3, 22], [1, 20], [-2, 18]]
    speed: 0.9
    pause_s: 5.0
    start_when_robot_within: 7.0
robot: {radius: 0.35, max_speed: 0.9, max_turn_rate: 1.0, max_accel: 0.8, max_turn_accel: 2.5}
camera: {width: 640, height: 480, fx: 500, rate_hz: 15, noise_sigma: 2.5, mount: {x: 0.25, z: 1.1}}
lidar: {beams: 360, fov_deg: 360, range_min: 0.1, range_max: 20, rate_hz: 10, noise_sigma: 0.02, dropout: 0.02, mount: {z: 0.4}}
base: {latency_s: 0.05, slip_sigma: 0.03, odom_scale_error: 0.015, odom_heading_drift: 0.004}
scenarios:
  static: {agents: false}
  dynamic: {}
  evening: {agents: false, lighting: {gain: 0.5, gamma: 1.35}, camera_noise_sigma: 4.0}
