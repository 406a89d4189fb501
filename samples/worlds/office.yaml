# Indoor office route, about 30 m, with a narrow walkway between desks (the paper's indoor scene).
# Scenarios: static (no people), people (the default as written: a colleague crosses the corridor),
# dim (evening light).
name: office
seed: 11
textures:
  posters: {kind: posters, seed: 1, colour: [215, 210, 195], tile_m: 3.0}
  posters_b: {kind: posters, seed: 2, colour: [190, 205, 220], tile_m: 2.5}
  bricks: {kind: bricks, seed: 3, colour: [160, 90, 70], tile_m: 2.0}
  desk: {kind: stones, seed: 4, colour: [120, 100, 80], tile_m: 1.0}
  carpet: {kind: tiles, seed: 5, colour: [110, 115, 125], tile_m: 2.0}
  ceiling: {kind: tiles, seed: 6, colour: [230, 230, 225], tile_m: 2.4}
  pillar: {kind: posters, seed: 7, colour: [200, 200, 200], tile_m: 1.5}
  person: {kind: foliage, seed: 8, colour: [60, 60, 160], tile_m: 1.0}
floor: {texture: carpet}
ceiling: {texture: ceiling, height: 2.8}
lighting: {gain: 1.0, gamma: 1.0}
walls:
  - {polyline: [[0, 0], [17, 0]], height: 2.8, texture: posters}
  - {polyline: [[17, 0], [17, 12]], height: 2.8, texture: bricks}
  - {polyline: [[17, 12], [0, 12], [0, 0]], height: 2.8, texture: posters_b}
  - {polyline: [[0, 3], [14.3, 3]], height: 2.8, texture: bricks}
  - {polyline: [[14.3, 3], [14.3, 5.2]], height: 2.8, texture: posters}
  - {polyline: [[3, 5], [3, 12]], height: 2.8, texture: posters}
boxes:
  # Desks with screens: the walkway between the two rows is 1.2 m wide.
  - {centre: [9.6, 6.5], size: [1.8, 0.8], height: 1.2, texture: desk}
  - {centre: [11.6, 6.5], size: [1.8, 0.8], height: 1.2, texture: desk}
  - {centre: [13.6, 6.5], size: [1.8, 0.8], height: 1.2, texture: desk}
  - {centre: [9.6, 8.5], size: [1.8, 0.8], height: 1.2, texture: desk}
  - {centre: [11.6, 8.5], size: [1.8, 0.8], height: 1.2, texture: desk}
  - {centre: [13.6, 8.5], size: [1.8, 0.8], height: 1.2, texture: desk}
  - {centre: [6, 10.8], size: [2.5, 1.0], height: 1.0, texture: desk}
pillars:
  - {centre: [6.0, 5.0], radius: 0.25, height: 2.8, texture: pillar}
  - {centre: [16.2, 10.5], radius: 0.25, height: 2.8, texture: pillar}
agents:
  - name: colleague
    shape: cylinder
    radius: 0.25
    height: 1.75
    texture: person
    waypoints: [[10, 0.4], [10, 2.6]]
    speed: 0.8
    loop: true
    pause_s: 2.0
    start_when_robot_within: 6.0
# (8, 1.5) lies on the first corridor: a route can be taught in two parts split there (--path-part 0 1, 1 5).
teach_path: [[1.5, 1.5], [8.0, 1.5], [15.5, 1.5], [15.5, 7.5], [8.0, 7.5], [8.0, 10.5]]
robot: {radius: 0.3, max_speed: 0.6, max_turn_rate: 1.2, max_accel: 0.8, max_turn_accel: 3.0}
camera: {width: 640, height: 480, fx: 500, rate_hz: 15, noise_sigma: 2.0, mount: {x: 0.2, z: 1.0}}
lidar: {beams: 360, fov_deg: 360, range_min: 0.1, range_max: 12, rate_hz: 10, noise_sigma: 0.01, dropout: 0.01, mount: {z: 0.3}}
base: {latency_s: 0.05, slip_sigma: 0.02, odom_scale_error: 0.01, odom_heading_drift: 0.005}
scenarios:
  static: {agents: false}
  people: {}
  dim: {agents: false, lighting: {gain: 0.55, gamma: 1.25}}
