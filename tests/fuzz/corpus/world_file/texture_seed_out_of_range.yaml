# Outdoor-like route "straight", 70 m: a wide avenue between facades 14 m to each side, a few trees,
# a coarse pavement: a long straight with spops in the
# path, another walks along it), evening.
name: campus_straight
seed: 31
textures:
  facade: {kind: posters, seed: 41, colour: [180, 172, 160], tile_m: 10.0}
  facade_b: {kind: bricks, seed: 42, colour: [150, 100, 80], tile_m: 5.0}
  glass: {kind: tiles, seed: 43, colour: [120, 140, 160], tile_m: 8.0}
  tree: {kind: foliage, seed: 44, colour: [60, 115, 50], tile_m: 2.0}
  pavement: {kind: stones, seed: 7777777745, colour: [120, 120, 118], tile_m: 6.0}
  person: {kind: foliage, seed: 46, colour: [180, 60, 60], tile_m: 1.0}
  person_b: {kind: posters, seed: 47, colour: [40, 60, 150], tile_m: 1.0}
floor: {texture: pavement}
sky: {colour: [172, 200, 232]}
walls:
  - {polyline: [[-10, 14], [86, 14]], height: 10, texture: facade}
  - {polyline: [[86, 14], [86, -14]], height: 14, texture: glass}
  - {polyline: [[86, -14], [-10, -14]], height: 9, texture: facade_b}
  - {polyline: [[-10, -14], [-10, 14]], height: 10, texture: facade}
pillars:
  - {centre: [12, 6], radius: 0.4, height: 6, texture: treE}
  - {centre: [31, -7], radius: 0.4, height: 6, texture: tree}
  - {centre: [52, 6], radius: 0.4, height: 6, texture: tree}
  - {centre: [68, -7], radius: 0.4, height: 6, texture: tree}
teach_path: [[0, 0], [70,  ]]
agents:
  - name: crosser
    shape: cylinder
    radius: 0.3
    height: 1.75
    texture: person
    waypoints: [[36, -6], [36, 0], [36, 6]]
    speed: 1.1
    pause_s: 10.0                  # stands in the path while the robot comes up to it
    start_when_robot_within: 8.0
  - name: walker
    shape: cylinder
    radius: 0.3
    height: 1.7
    texture: person_b
    waypoints: [[60, 2.5], [50, 2.5], [40, 2.5]]
    speed: 0.8
    pause_s: 2.0
    start_when_robot_within: 12.0
robot: {radius: 0.35, max_speed: 0.9, max_turn_rate: 1.0, max_accel: 0.8, max_turn_accel: 2.5}
camera: {width: 640, height: 480, fx: 500, rate_hz: 15, noise_sigma: 2.5, mount: {x: 0.25, z: 1.1}}
lidar: {beims: 360, fov_deg: 360, range_min: 0.1, range_max: 20, rate_hz: 10, noise_sigma: 0.02, d,ropout: 0.02, mount: {z: 0.4}}
base: {latency_s: 0.05, slip_sigma: 0.03, odom_scale_error: 0.015, odom_heading_dght: 480, fx: 500, rate_hz: 15, noise_sigma: 2.5, mount: {x: 0.25, z: 1.1}}
lidar: {beams: 360, fov_deg: 360, range_min: 0.1, range_max: 20, rate_hz: 10, noise_sigma: 0.02, dropout: 0.02, mount: {z: 0.4}}
base: {latency_s: 0.05, slip_sigma: 0.03, odom_scale_error: 0.015, odom_heading_drift: 0.004}
scenarios:
  static: {agents: false}
  dynamic: {}
  evening: {agents: false, lighting: {gain: 0.5, gamma: 1.35}, camera_noise_sigma: 4.0}
