# Bearnav-style (issue 12, method 4): the keyframe is the one at the odometry's distance along the
# route (no keyframe tracking by matching), the heading is corrected by its feature flow (the histogram
# mode of the horizontal displacements, vision.flow.statistic: mode, the default), the speed is the
# taught speed; it arrives where its odometry says the route ends
# (runtime/repeat/include/ffi/repeat/odometry_replay.hpp). Local planner and safety rules: ffi-vtr's.
repeat:
  method: bearnav
