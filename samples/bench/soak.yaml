# The soak of issue 14: 51 seeded closed-loop runs of ffi-vtr (defaults) with people in the path: the
# office with its colleague crossing the corridor, and both campus routes with their walkers, joggers and
# cart. Each seed varies the simulator's noise and slip, draws a start offset (up to 0.3 m sideways and
# 8 degrees) and delays every person's start by up to 8 s after their trigger, so that encounters differ
# from run to run. What is held: 0 collisions, and every run arrives or stops safely with its reason.
# The routes are the core table's (same worlds and teach), so a work folder's maps are shared with it.
#
#   ffi-bench run samples/bench/soak.yaml --results docs/benchmarks/soak.jsonl --work /work/bench-work
#   ffi-bench table --results docs/benchmarks/soak.jsonl --matrix samples/bench/soak.yaml -o docs/benchmarks/soak
routes:
  campus_path1: {world: ../worlds/campus_path1.yaml}
  campus_path2: {world: ../worlds/campus_path2.yaml}
  office: {world: ../worlds/office.yaml}
cells:
  - {name: office_people_soak, route: office, scenario: people, start_offset_range: [0.3, 8], agent_delay_max_s: 8, max_duration_s: 200}
  - {name: campus_path1_dynamic_soak, route: campus_path1, scenario: dynamic, start_offset_range: [0.3, 8], agent_delay_max_s: 8, max_duration_s: 450}
  - {name: campus_path2_dynamic_soak, route: campus_path2, scenario: dynamic, start_offset_range: [0.3, 8], agent_delay_max_s: 8, max_duration_s: 600}
methods:
  - {name: ffi_vtr}
seeds: [101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111, 112, 113, 114, 115, 116, 117]
quick: {cells: [office_people_soak], methods: [ffi_vtr], seeds: [101, 102]}
