# Odometry replay (issue 12, method 3): no vision; pure pursuit of the taught odometry path on wheel
# odometry alone, at the taught speed, braked before corners and the end
# (runtime/repeat/include/ffi/repeat/odometry_replay.hpp). What metric teach-and-repeat degrades to
# when its localisation fails. The local planner and the safety rules are ffi-vtr's.
repeat:
  method: odometry_replay
