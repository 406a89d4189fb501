# Worlds nobody tuned for: six random worlds from `ffi-sim generate` (samples/worlds/generated: four
# outdoor routes of 80 m, seeds 1 to 4, and two indoor routes of 35 m, seeds 1 and 2, all with the
# generator's defaults), each static and dynamic (people cross the path and stop in it), ffi-vtr with its
# defaults and the best baseline of the core table (odometry replay), 3 seeds. The seeds were chosen
# before any run, and nothing was changed after seeing the results (docs/benchmarks.md).
#
#   ffi-bench run samples/bench/generated.yaml --results docs/benchmarks/generated.jsonl
#   ffi-bench table --matrix samples/bench/generated.yaml --results docs/benchmarks/generated.jsonl -o docs/benchmarks/generated
routes:
  outdoor_1: {world: ../worlds/generated/outdoor_1.yaml}
  outdoor_2: {world: ../worlds/generated/outdoor_2.yaml}
  outdoor_3: {world: ../worlds/generated/outdoor_3.yaml}
  outdoor_4: {world: ../worlds/generated/outdoor_4.yaml}
  indoor_1: {world: ../worlds/generated/indoor_1.yaml}
  indoor_2: {world: ../worlds/generated/indoor_2.yaml}
# A run is given up after max_duration_s (about 3 times the teach).
cells:
  - {name: outdoor_1_static, route: outdoor_1, scenario: static, max_duration_s: 360}
  - {name: outdoor_1_dynamic, route: outdoor_1, scenario: dynamic, max_duration_s: 360}
  - {name: outdoor_2_static, route: outdoor_2, scenario: static, max_duration_s: 360}
  - {name: outdoor_2_dynamic, route: outdoor_2, scenario: dynamic, max_duration_s: 360}
  - {name: outdoor_3_static, route: outdoor_3, scenario: static, max_duration_s: 360}
  - {name: outdoor_3_dynamic, route: outdoor_3, scenario: dynamic, max_duration_s: 360}
  - {name: outdoor_4_static, route: outdoor_4, scenario: static, max_duration_s: 360}
  - {name: outdoor_4_dynamic, route: outdoor_4, scenario: dynamic, max_duration_s: 360}
  - {name: indoor_1_static, route: indoor_1, scenario: static, max_duration_s: 240}
  - {name: indoor_1_dynamic, route: indoor_1, scenario: dynamic, max_duration_s: 240}
  - {name: indoor_2_static, route: indoor_2, scenario: static, max_duration_s: 240}
  - {name: indoor_2_dynamic, route: indoor_2, scenario: dynamic, max_duration_s: 240}
methods:
  - {name: ffi_vtr}
  - {name: odometry_replay, config: odometry_replay.yaml}
seeds: [1, 2, 3]
quick: {cells: [outdoor_1_static, indoor_1_static], methods: [ffi_vtr], seeds: [1]}
