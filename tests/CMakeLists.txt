include(GoogleTest)

# ffi_add_gtest(<target> SOURCES ... LIBS ... [TIMEOUT s]): one GoogleTest executable, its tests registered
# with CTest under their GoogleTest names (Suite.Case), so `ctest -R Sigkill` selects them. Test code is
# compiled at -O1: a quarter less compile time than the build type's -O3 (21.4 -> 15.3 s for the largest
# file); it runs long only where it calls the libraries (built with the build type's flags) or the
# executables.
function(ffi_add_gtest target)
  cmake_parse_arguments(ARG "" "TIMEOUT;RESOURCE_LOCK" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main ffi_warnings)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_options(${target} PRIVATE -O1)
  target_compile_definitions(${target} PRIVATE
    FFI_SOURCE_DIR="${CMAKE_SOURCE_DIR}" FFI_SHARED_DIR_DEFAULT="${FFI_SHARED_DIR}"
    FFI_TEST_FIXTURE_DIR="${CMAKE_BINARY_DIR}/test-fixtures")
  if(ARG_RESOURCE_LOCK)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT} RESOURCE_LOCK ${ARG_RESOURCE_LOCK})
  else()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  endif()
endfunction()

# The closed-loop tests charge the loop's compute time to simulated time, so two of them sharing the
# 2 cores would each see a robot with half a computer: they hold one lock and run one at a time (the
# short unit tests run beside them).
ffi_add_gtest(closed_loop_tests
  SOURCES closed_loop/closed_loop_test.cpp
  LIBS ffi::repeat ffi::sim nlohmann_json::nlohmann_json yaml-cpp
  TIMEOUT 1200
  RESOURCE_LOCK closed_loop_cpu)
target_compile_definitions(closed_loop_tests PRIVATE FFI_MAP_EXE="$<TARGET_FILE:ffi-map>"
  FFI_TEACH_EXE="$<TARGET_FILE:ffi-teach>" FFI_REPEAT_EXE="$<TARGET_FILE:ffi-repeat>")
add_dependencies(closed_loop_tests ffi-map ffi-teach ffi-repeat)

# The ROS 1 bridge's tests (only with ROS 1; its message headers need C++17).
if(FFI_HAVE_ROS)
  ffi_add_gtest(ros_tests
    SOURCES ros/bag_import_test.cpp ros/cloud_to_scan_test.cpp
    LIBS ffi_bag_import ffi::mapformat ffi::ros_messages ffi::ros_drivers nlohmann_json::nlohmann_json opencv_imgcodecs
    TIMEOUT 900)
  ffi_ros_cxx17(ros_tests)
  target_include_directories(ros_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/ros)
  target_compile_definitions(ros_tests PRIVATE FFI_MAP_EXE="$<TARGET_FILE:ffi-map>" FFI_TEACH_EXE="$<TARGET_FILE:ffi-teach>")
  add_dependencies(ros_tests ffi-map ffi-teach)
  # The drivers over topics, against a real rosmaster started by each test process on a free port.
  ffi_add_gtest(ros_live_tests
    SOURCES ros/ros_drivers_test.cpp
    LIBS ffi::ros_drivers ffi::ros_messages ffi::mapformat ffi_ros1_node opencv_imgcodecs
    TIMEOUT 120)
  ffi_ros_cxx17(ros_live_tests)
  target_compile_definitions(ros_live_tests PRIVATE FFI_ROSMASTER="${FFI_ROSMASTER}" FFI_MAP_EXE="$<TARGET_FILE:ffi-map>"
    FFI_REPEAT_EXE="$<TARGET_FILE:ffi-repeat>" FFI_SAMPLE_SESSION_EXE="$<TARGET_FILE:ffi-sample-session>"
    FFI_TEACH_EXE="$<TARGET_FILE:ffi-teach>" FFI_SIM_ROS_EXE="$<TARGET_FILE:ffi-sim-ros>" FFI_ROS_PACKAGE_PARENT="${CMAKE_BINARY_DIR}/ros")
  add_dependencies(ros_live_tests ffi-map ffi-repeat ffi-teach ffi-sim-ros ffi-sample-session ffi_ros_package)
  # Teach and repeat through ROS with the simulator behind the topics (ffi-sim-ros), in wall time: one
  # at a time with the other closed-loop tests (they share the CPU lock).
  ffi_add_gtest(ros_closed_loop_tests
    SOURCES ros/ros_closed_loop_test.cpp
    LIBS ffi::mapformat nlohmann_json::nlohmann_json
    TIMEOUT 900
    RESOURCE_LOCK closed_loop_cpu)
  target_include_directories(ros_closed_loop_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/ros)
  target_compile_definitions(ros_closed_loop_tests PRIVATE FFI_ROSMASTER="${FFI_ROSMASTER}" FFI_MAP_EXE="$<TARGET_FILE:ffi-map>"
    FFI_TEACH_EXE="$<TARGET_FILE:ffi-teach>" FFI_REPEAT_EXE="$<TARGET_FILE:ffi-repeat>" FFI_SIM_ROS_EXE="$<TARGET_FILE:ffi-sim-ros>")
  add_dependencies(ros_closed_loop_tests ffi-map ffi-teach ffi-repeat ffi-sim-ros)
endif()

ffi_add_gtest(mapformat_tests
  SOURCES mapformat/session_store_test.cpp
          mapformat/map_store_test.cpp
          mapformat/map_scale_test.cpp
          mapformat/bad_input_test.cpp
          mapformat/sigkill_test.cpp
          mapformat/schema_doc_test.cpp
          mapformat/message_rows_test.cpp
          mapformat/schema_migration_test.cpp
  LIBS ffi::mapformat SQLite::SQLite3)

add_subdirectory(install)

ffi_add_gtest(vision_tests
  SOURCES vision/michigan_flow_test.cpp
          vision/feature_flow_test.cpp
          vision/extractor_errors_test.cpp
          vision/matcher_test.cpp
          vision/vision_config_test.cpp
          vision/shift_scale_ransac_test.cpp
          vision/fundamental_ransac_test.cpp
          vision/xfeat_graph_rewrite_test.cpp
          vision/onednn_network_test.cpp
  LIBS ffi::vision opencv_imgcodecs)

if(FFI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(vision_benchmark benchmarks/vision_benchmark.cpp)
  target_link_libraries(vision_benchmark PRIVATE ffi::vision benchmark::benchmark ffi_warnings)
  target_include_directories(vision_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(vision_benchmark PRIVATE FFI_SHARED_DIR_DEFAULT="${FFI_SHARED_DIR}")
  add_executable(verifier_comparison benchmarks/verifier_comparison.cpp)
  target_link_libraries(verifier_comparison PRIVATE ffi::vision CLI11::CLI11 opencv_imgcodecs ffi_warnings)
  target_include_directories(verifier_comparison PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(verifier_comparison PRIVATE FFI_SHARED_DIR_DEFAULT="${FFI_SHARED_DIR}")
  add_executable(storage_comparison benchmarks/storage_comparison.cpp)
  target_link_libraries(storage_comparison PRIVATE ffi::vision ffi::sim CLI11::CLI11 opencv_imgcodecs ffi_warnings)
  target_include_directories(storage_comparison PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(storage_comparison PRIVATE FFI_SOURCE_DIR="${CMAKE_SOURCE_DIR}" FFI_SHARED_DIR_DEFAULT="${FFI_SHARED_DIR}")
endif()

ffi_add_gtest(toolkit_tests
  SOURCES toolkit/map_builder_test.cpp
          toolkit/ffi_map_cli_test.cpp
          toolkit/keyframe_selector_test.cpp
          toolkit/configuration_doc_test.cpp
          toolkit/config_sweep_test.cpp
          toolkit/command_line_test.cpp
          toolkit/map_edit_test.cpp
          toolkit/map_report_test.cpp
          toolkit/telemetry_log_test.cpp
          toolkit/line_chart_test.cpp
  LIBS ffi::toolkit ffi::mapformat ffi::robot ffi::teach ffi::repeat opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
target_compile_definitions(toolkit_tests PRIVATE
  FFI_MAP_EXE="$<TARGET_FILE:ffi-map>" FFI_SAMPLE_SESSION_EXE="$<TARGET_FILE:ffi-sample-session>" FFI_REPEAT_EXE="$<TARGET_FILE:ffi-repeat>"
  FFI_TEACH_EXE="$<TARGET_FILE:ffi-teach>" FFI_SIM_EXE="$<TARGET_FILE:ffi-sim>")
add_dependencies(toolkit_tests ffi-map ffi-sample-session ffi-repeat ffi-teach ffi-sim)
if(FFI_HAVE_ROS)
  target_compile_definitions(toolkit_tests PRIVATE FFI_SIM_ROS_EXE="$<TARGET_FILE:ffi-sim-ros>")
  add_dependencies(toolkit_tests ffi-sim-ros)
endif()

ffi_add_gtest(drivers_tests
  SOURCES drivers/carmen_log_test.cpp
          drivers/camera_test.cpp
          drivers/session_replay_test.cpp
          drivers/base_watchdog_test.cpp
          drivers/ros_robot_file_test.cpp
  LIBS ffi::drivers ffi::robot opencv_videoio opencv_imgproc)

ffi_add_gtest(sim_tests
  SOURCES sim/sim_geometry_test.cpp
          sim/sim_dynamics_test.cpp
          sim/world_loader_test.cpp
          sim/world_generator_test.cpp
  LIBS ffi::sim opencv_imgcodecs nlohmann_json::nlohmann_json)
target_compile_definitions(sim_tests PRIVATE FFI_SIM_EXE="$<TARGET_FILE:ffi-sim>")
add_dependencies(sim_tests ffi-sim)

if(FFI_BUILD_BENCHMARKS)
  add_executable(sim_benchmark benchmarks/sim_benchmark.cpp)
  target_link_libraries(sim_benchmark PRIVATE ffi::sim benchmark::benchmark ffi_warnings)
  target_compile_definitions(sim_benchmark PRIVATE FFI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

ffi_add_gtest(repeat_tests
  SOURCES repeat/repeat_components_test.cpp
          repeat/repeat_safety_test.cpp
          repeat/cycle_record_test.cpp
          repeat/detour_planner_test.cpp
          repeat/odometry_travel_test.cpp
          repeat/odometry_bridge_test.cpp
          repeat/odometry_replay_test.cpp
          repeat/published_behaviour_test.cpp
          repeat/tracking_lag_test.cpp
          repeat/path_deviation_test.cpp
          repeat/turn_in_place_test.cpp
          repeat/stuck_recovery_test.cpp
          repeat/heading_damper_test.cpp
          repeat/heading_controller_test.cpp
          repeat/heading_place_test.cpp
          repeat/moving_obstacles_test.cpp
          repeat/passive_safety_test.cpp
          repeat/passing_lane_test.cpp
  LIBS ffi::repeat ffi::vision)

if(FFI_BUILD_BENCHMARKS)
  add_executable(repeat_benchmark benchmarks/repeat_benchmark.cpp)
  target_link_libraries(repeat_benchmark PRIVATE ffi::repeat ffi::robot ffi::teach ffi::toolkit CLI11::CLI11 ffi_warnings)
  target_include_directories(repeat_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(repeat_benchmark PRIVATE FFI_SOURCE_DIR="${CMAKE_SOURCE_DIR}" FFI_SHARED_DIR_DEFAULT="${FFI_SHARED_DIR}")
endif()


# ffi-bench (the closed-loop benchmark harness): its matrix, results and tables; and one tiny cell run
# through the real executables, in the closed-loop lock (it charges compute time like the others).
ffi_add_gtest(bench_tests
  SOURCES toolkit/bench_test.cpp
  LIBS ffi_bench)
ffi_add_gtest(bench_smoke_tests
  SOURCES toolkit/bench_smoke_test.cpp
  LIBS ffi_bench
  TIMEOUT 600
  RESOURCE_LOCK closed_loop_cpu)
add_dependencies(bench_smoke_tests ffi-bench ffi-map ffi-teach ffi-repeat)
target_compile_definitions(bench_smoke_tests PRIVATE FFI_BENCH_EXE="$<TARGET_FILE:ffi-bench>")
add_subdirectory(fuzz)
