# The extended rows of issue 12, for ffi-vtr and the best baseline of the core table: odometry replay,
# the lowest end-point distance of the baselines on every outdoor cell and the only one that arrives in
# all of them (docs/benchmarks.md; change `methods` if another baseline wins there): illumination
# (evening outdoors, dim indoors), appearance change (the Michigan park taught in July, repeated in
# January: real GRIEF photographs, needs XFeat and the shared data), a start offset of 0.5 m and 10
# degrees, and two more outdoor routes (a long straight with sparse far texture, a loop with tight
# turns); 3 seeds each. Its results are kept apart from the core table's:
#
#   ffi-bench run samples/bench/extended.yaml --results docs/benchmarks/extended.jsonl
#   ffi-bench table --matrix samples/bench/extended.yaml --results docs/benchmarks/extended.jsonl -o docs/benchmarks/extended
routes:
  campus_path1: {world: ../worlds/campus_path1.yaml}
  office: {world: ../worlds/office.yaml}
  michigan_summer: {world: ../worlds/michigan_park.yaml, teach_scenario: summer}
  campus_straight: {world: ../worlds/campus_straight.yaml}
  campus_loop: {world: ../worlds/campus_loop.yaml}
cells:
  - {name: campus_path1_evening, route: campus_path1, scenario: evening, max_duration_s: 450}
  - {name: office_dim, route: office, scenario: dim, max_duration_s: 200}
  - {name: michigan_summer_to_winter, route: michigan_summer, scenario: winter, max_duration_s: 300}
  - {name: office_start_offset, route: office, scenario: static, start_offset: [0.5, 10], max_duration_s: 200}
  - {name: campus_path1_start_offset, route: campus_path1, scenario: static, start_offset: [0.5, 10], max_duration_s: 450}
  - {name: campus_straight_static, route: campus_straight, scenario: static, max_duration_s: 450}
  - {name: campus_straight_dynamic, route: campus_straight, scenario: dynamic, max_duration_s: 450}
  - {name: campus_loop_static, route: campus_loop, scenario: static, max_duration_s: 450}
  - {name: campus_loop_dynamic, route: campus_loop, scenario: dynamic, max_duration_s: 450}
methods:
  - {name: ffi_vtr}
  - {name: odometry_replay, config: odometry_replay.yaml}
seeds: [1, 2, 3]
quick: {cells: [campus_straight_static, campus_loop_static], methods: [ffi_vtr], seeds: [1]}
