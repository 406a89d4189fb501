# ffi-vtr with the paper's literal choices (issue 12, method 2): the flow is the mean horizontal
# displacement over the inliers (the paper's f(q|r)), the goal is the most probable event's direction,
# no slow-down before corners or the end, and none of the additions that are not in the paper
# (proportional steering, the taught-turn feed-forward, the odometry bridge, and the tracker's places
# by the flow's heading in turns and at their ends, and by the scale ratio on straights, 2026-12-24). Everything else, the
# local planner, the safety rules and the rest of the tracker included, as ffi-vtr's defaults.
vision:
  flow:
    statistic: mean
repeat:
  tracking:
    place_by_heading: false
    turn_ends_by_heading: false
    cell_by_scale: false
  probability:
    expected_direction: false
  candidates:
    corner_lookahead_m: 0
    corner_decel: 0
    turn_feedforward: false
    full_speed_p_straight: 1   # v = slow + (fast - slow) p(straight), as before 2026-12-24
  steering:
    proportional: false
  bridge:
    enabled: false
