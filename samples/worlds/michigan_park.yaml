# Seasonal route "Michigan park", about 47 m: a U round a block, 7 m wide, whose walls carry the real
# photographs of the GRIEF "Michigan" places (shared/datasets/grief_michigan, found through
# $FFI_SHARED_DIR or the build's shared folder; never copied here), one place per wall, 10 m per photo.
# Taught as written: July (month 07). Scenario "winter": the same walls in January (month 01), each photo
# rolled by the data set's ground-truth shift between the two months (angles.txt, month 07 column) so
# that only the appearance changes, not where things are; snow on the ground, a grey sky, bare trees.
# Scenario "summer": as written, without the people.
name: michigan_park
seed: 31
textures:
  place1: {file: "shared:datasets/grief_michigan/images/0701.png", tile_m: 10.0}
  place2: {file: "shared:datasets/grief_michigan/images/0702.png", tile_m: 10.0}
  place3: {file: "shared:datasets/grief_michigan/images/0703.png", tile_m: 10.0}
  place4: {file: "shared:datasets/grief_michigan/images/0704.png", tile_m: 10.0}
  place5: {file: "shared:datasets/grief_michigan/images/0705.png", tile_m: 10.0}
  grass: {kind: foliage, seed: 32, colour: [70, 125, 60], tile_m: 3.0}
  tree: {kind: foliage, seed: 33, colour: [55, 115, 45], tile_m: 2.0}
  person: {kind: posters, seed: 34, colour: [60, 60, 170], tile_m: 1.0}
floor: {texture: grass}
sky: {colour: [135, 180, 235]}
walls:
  # Outer side of the U (right of the robot), then the block it goes round (left).
  - {polyline: [[-3, -3.5], [7, -3.5]], height: 3.75, texture: place1}
  - {polyline: [[7, -3.5], [17, -3.5]], height: 3.75, texture: place2}
  - {polyline: [[17, -3.5], [23.5, -3.5], [23.5, 5.5]], height: 3.75, texture: place3}
  - {polyline: [[23.5, 5.5], [23.5, 15.5], [13.5, 15.5]], height: 3.75, texture: place4}
  - {polyline: [[13.5, 15.5], [2, 15.5]], height: 3.75, texture: place5}
  - {polyline: [[-3, 3.5], [6.5, 3.5]], height: 3.75, texture: place4}
  - {polyline: [[6.5, 3.5], [16.5, 3.5]], height: 3.75, texture: place5}
  - {polyline: [[16.5, 3.5], [16.5, 8.5], [11.5, 8.5]], height: 3.75, texture: place1}
  - {polyline: [[11.5, 8.5], [2, 8.5], [2, 3.5]], height: 3.75, texture: place2}
pillars:
  - {centre: [21.5, -2], radius: 0.35, height: 5, texture: tree}
  - {centre: [21.5, 14], radius: 0.35, height: 5, texture: tree}
teach_path: [[0, 0], [20, 0], [20, 12], [5, 12]]
agents:
  - name: walker
    shape: cylinder
    radius: 0.3
    height: 1.75
    texture: person
    waypoints: [[12, -2.5], [12, 0], [12, 2.5]]
    speed: 1.0
    pause_s: 10.0
    start_when_robot_within: 6.0
robot: {radius: 0.35, max_speed: 0.9, max_turn_rate: 1.0, max_accel: 0.8, max_turn_accel: 2.5}
camera: {width: 640, height: 480, fx: 500, rate_hz: 15, noise_sigma: 2.5, mount: {x: 0.25, z: 1.1}}
lidar: {beams: 360, fov_deg: 360, range_min: 0.1, range_max: 20, rate_hz: 10, noise_sigma: 0.02, dropout: 0.02, mount: {z: 0.4}}
base: {latency_s: 0.05, slip_sigma: 0.03, odom_scale_error: 0.015, odom_heading_drift: 0.004}
scenarios:
  summer: {agents: false}
  winter:
    agents: false
    textures:
      place1: {file: "shared:datasets/grief_michigan/images/0101.png", tile_m: 10.0, shift_px: -10}
      place2: {file: "shared:datasets/grief_michigan/images/0102.png", tile_m: 10.0, shift_px: 10}
      place3: {file: "shared:datasets/grief_michigan/images/0103.png", tile_m: 10.0, shift_px: -26}
      place4: {file: "shared:datasets/grief_michigan/images/0104.png", tile_m: 10.0, shift_px: -24}
      place5: {file: "shared:datasets/grief_michigan/images/0105.png", tile_m: 10.0, shift_px: -21}
      grass: {kind: plain, seed: 32, colour: [230, 230, 235], tile_m: 3.0}
      tree: {kind: foliage, seed: 33, colour: [70, 75, 80], tile_m: 2.0}
    sky: {colour: [185, 188, 192]}
  winter_people:
    textures:
      place1: {file: "shared:datasets/grief_michigan/images/0101.png", tile_m: 10.0, shift_px: -10}
      place2: {file: "shared:datasets/grief_michigan/images/0102.png", tile_m: 10.0, shift_px: 10}
      place3: {file: "shared:datasets/grief_michigan/images/0103.png", tile_m: 10.0, shift_px: -26}
      place4: {file: "shared:datasets/grief_michigan/images/0104.png", tile_m: 10.0, shift_px: -24}
      place5: {file: "shared:datasets/grief_michigan/images/0105.png", tile_m: 10.0, shift_px: -21}
      grass: {kind: plain, seed: 32, colour: [230, 230, 235], tile_m: 3.0}
    sky: {colour: [185, 188, 192]}
