build:
  store_images: true
  image_encoding: jpeg
  image_quality: 85
  descriptors: i8
  keyframes:
    min_displacement_px: 24
vision:
  backend: orb
  orb:
    max_features: 500
  verifier:
    max_iterations: 500
repeat:
  tracking:
    lost_after_frames: 10
  candidates:
    speed: 0.3
  grid:
    cell_m: 0.05
