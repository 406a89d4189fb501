# toolkit: the offline map tools. The library holds the algorithms and the map builder; the ffi-map
# executable holds one file per subcommand.
ffi_library(toolkit SOURCES
  src/build/keyframe_selector.cpp
  src/build/map_build_config.cpp
  src/build/map_builder.cpp
  src/edit/map_editor.cpp
  src/diff/map_diff.cpp
  src/plot/line_chart.cpp
  src/plot/telemetry_plot.cpp
  src/telemetry/telemetry_log.cpp
  src/review/map_review.cpp)
target_link_libraries(ffi_toolkit PUBLIC ffi::vision ffi::mapformat ffi::repeat nlohmann_json::nlohmann_json
                      PRIVATE opencv_imgcodecs opencv_imgproc)

add_executable(ffi-map
  src/main.cpp
  src/command_support.cpp
  src/build_command.cpp
  src/inspect_command.cpp
  src/check_command.cpp
  src/config_command.cpp
  src/edit_command.cpp
  src/diff_command.cpp
  src/report_command.cpp
  src/html_report.cpp
  src/match_command.cpp
  src/match_drawing.cpp
  src/telemetry_command.cpp
  src/import_bag_command.cpp
  src/upgrade_command.cpp
  src/pairs_file.cpp)
target_link_libraries(ffi-map PRIVATE ffi::toolkit ffi::vision ffi::mapformat ffi::cli opencv_imgcodecs CLI11::CLI11
                      nlohmann_json::nlohmann_json ffi_warnings)
if(FFI_HAVE_ROS)
  # ROS 1 bag import (not part of the installed library: its headers need ROS's).
  add_library(ffi_bag_import STATIC src/import/bag_import.cpp src/import/bag_structure.cpp)
  target_include_directories(ffi_bag_import PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(ffi_bag_import PUBLIC ffi::mapformat ffi::ros_messages PRIVATE ffi_warnings)
  ffi_ros_cxx17(ffi_bag_import)
  target_link_libraries(ffi-map PRIVATE ffi_bag_import)
  target_compile_definitions(ffi-map PRIVATE FFI_HAVE_ROS)
endif()
install(TARGETS ffi-map RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ffi-bench: the closed-loop benchmark harness (docs/benchmarks.md). It runs the executables below, so it
# knows where the build put them; installed beside them it uses those instead. The library (matrix,
# results, tables, runner) is not installed; the tests link it.
add_library(ffi_bench STATIC
  src/bench/bench_matrix.cpp
  src/bench/bench_result.cpp
  src/bench/bench_runner.cpp
  src/bench/bench_table.cpp)
target_include_directories(ffi_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/bench)
target_link_libraries(ffi_bench PUBLIC ffi::toolkit ffi::repeat ffi::mapformat ffi::config nlohmann_json::nlohmann_json yaml-cpp
                      PRIVATE opencv_imgcodecs ffi_warnings)
target_compile_definitions(ffi_bench PRIVATE FFI_BENCH_TEACH_EXE="$<TARGET_FILE:ffi-teach>" FFI_BENCH_MAP_EXE="$<TARGET_FILE:ffi-map>"
                           FFI_BENCH_REPEAT_EXE="$<TARGET_FILE:ffi-repeat>")
add_executable(ffi-bench src/bench/bench_main.cpp)
target_link_libraries(ffi-bench PRIVATE ffi_bench CLI11::CLI11 ffi_warnings)
