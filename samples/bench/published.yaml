# The authors' published behaviour (issue 12, method 5): one decision per 40 camera frames, the live
# image against the tracked keyframe K_g and K_g+3, a single-value dead band of +-28.5 px (at 640 px,
# scaled to the image width) with 45 degree turns beyond it, and the end 9 keyframes before the last
# (runtime/repeat/include/ffi/repeat/published_behaviour.hpp). The flow is the mean displacement (the
# paper's definition); ffi-vtr's additions that the release does not have are off (the odometry bridge,
# the taught-turn feed-forward). Tracker, speed policy, local planner and safety rules: ffi-vtr's.
vision:
  flow:
    statistic: mean
repeat:
  method: published
  published:
    decision_every_frames: 40
    ahead_keyframes: 3
    dead_band_px: 28.5
    reference_width_px: 640
    turn_goal_deg: 45
    stop_keyframes_before_end: 9
  candidates:
    turn_feedforward: false
  bridge:
    enabled: false
