# The core table of issue 12 in the paper's layout: campus path 1 and 2, static and dynamic (people walk
# into and stand in the path), and the office, static; every method; 3 simulator seeds (noise, slip,
# the agents' timing). Each route is taught once (static, seed 1, camera at 10 Hz) and mapped with the
# default features (XFeat where its model is found).
#
#   ffi-bench run samples/bench/core.yaml            # resumable: finished runs are skipped
#   ffi-bench run samples/bench/core.yaml --quick    # office and campus path 1 static, two methods, one seed
#   ffi-bench table --matrix samples/bench/core.yaml # docs/benchmarks/table.md and figures
routes:
  campus_path1: {world: ../worlds/campus_path1.yaml}
  campus_path2: {world: ../worlds/campus_path2.yaml}
  office: {world: ../worlds/office.yaml}
# A run is given up after max_duration_s (about 3 times the teach: ffi-vtr takes 1.1 to 1.3 times).
cells:
  - {name: campus_path1_static, route: campus_path1, scenario: static, max_duration_s: 450}
  - {name: campus_path1_dynamic, route: campus_path1, scenario: dynamic, max_duration_s: 450}
  - {name: campus_path2_static, route: campus_path2, scenario: static, max_duration_s: 600}
  - {name: campus_path2_dynamic, route: campus_path2, scenario: dynamic, max_duration_s: 600}
  - {name: office_static, route: office, scenario: static, max_duration_s: 200}
methods:
  - {name: ffi_vtr}                                        # the defaults
  - {name: ffi_vtr_paper, config: paper_literal.yaml}      # the paper's literal choices
  - {name: odometry_replay, config: odometry_replay.yaml}  # no vision
  - {name: bearnav, config: bearnav.yaml}                  # keyframe by odometry distance, heading from its flow
  - {name: published, config: published.yaml}              # the authors' released behaviour
seeds: [1, 2, 3]
quick: {cells: [office_static, campus_path1_static], methods: [ffi_vtr, odometry_replay], seeds: [1]}
