# repeat: the on-robot repeat runtime (tracking, movement probability, LiDAR grid with PCL, trajectory
# candidates, safety, end of route, telemetry) and the ffi-repeat executable.
find_package(PCL 1.10 REQUIRED COMPONENTS common filters)
ffi_library(repeat SOURCES
  src/motion_probability.cpp
  src/obstacle_grid.cpp
  src/trajectory_candidates.cpp
  src/route_keyframes.cpp
  src/keyframe_tracker.cpp
  src/repeat_config.cpp
  src/repeat_loop.cpp)
target_include_directories(ffi_repeat SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(ffi_repeat PUBLIC ffi::vision ffi::drivers ffi::mapformat nlohmann_json::nlohmann_json
                      PRIVATE ${PCL_LIBRARIES})

add_executable(ffi-repeat app/ffi_repeat_main.cpp)
target_link_libraries(ffi-repeat PRIVATE ffi::repeat ffi::sim ffi::toolkit ffi::config opencv_imgcodecs CLI11::CLI11 ffi_warnings)
install(TARGETS ffi-repeat RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# PCL's Debian build uses the baseline x86-64 instruction set; Eigen's alignment must match it in the
# one file that hands Eigen-holding PCL objects back and forth, or memory is freed with the wrong layout.
if(FFI_HAS_X86_64_V3)
  set_source_files_properties(src/obstacle_grid.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64")
endif()
