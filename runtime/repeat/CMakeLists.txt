# repeat: the on-robot repeat runtime (localisation, guidance, LiDAR grid with PCL, trajectory
# candidates, safety supervisor, end of route, typed telemetry) and the ffi-repeat executable.
find_package(PCL 1.10 REQUIRED COMPONENTS common filters)
ffi_library(repeat SOURCES
  src/motion_probability.cpp
  src/obstacle_grid.cpp
  src/moving_obstacles.cpp
  src/passive_safety.cpp
  src/moving_evasion.cpp
  src/trajectory_candidates.cpp
  src/stuck_recovery.cpp
  src/odometry_bridge.cpp
  src/odometry_replay.cpp
  src/published_behaviour.cpp
  src/turn_in_place.cpp
  src/odometry_travel.cpp
  src/route_keyframes.cpp
  src/heading_place.cpp
  src/keyframe_tracker.cpp
  src/localisation.cpp
  src/guidance.cpp
  src/heading_controller.cpp
  src/heading_damper.cpp
  src/detour_planner.cpp
  src/detour_motion.cpp
  src/arrival_detector.cpp
  src/safety_supervisor.cpp
  src/cycle_record.cpp
  src/repeat_config.cpp
  src/map_vision.cpp
  src/passing_lane.cpp
  src/repeat_loop.cpp
  src/tracking_lag.cpp
  src/path_deviation.cpp)
target_include_directories(ffi_repeat SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(ffi_repeat PUBLIC ffi::vision ffi::drivers ffi::mapformat ffi::config nlohmann_json::nlohmann_json
                      PRIVATE ${PCL_LIBRARIES})

# The on-robot executable: the repeat library, the drivers through the robot factory, nothing of the
# toolkit and no plotting (ffi-map telemetry draws the pictures).
add_executable(ffi-repeat app/ffi_repeat_main.cpp)
target_link_libraries(ffi-repeat PRIVATE ffi::repeat ffi::robot ffi::config ffi::cli CLI11::CLI11 ffi_warnings)
if(FFI_HAVE_ROS)
  target_link_libraries(ffi-repeat PRIVATE ffi_ros_robot ffi_ros_drivers)
  target_compile_definitions(ffi-repeat PRIVATE FFI_HAVE_ROS)
endif()
install(TARGETS ffi-repeat RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# PCL's Debian build uses the baseline x86-64 instruction set; Eigen's alignment must match it in the
# one file that hands Eigen-holding PCL objects back and forth, or memory is freed with the wrong layout.
if(FFI_HAS_X86_64_V3)
  set_source_files_properties(src/obstacle_grid.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64")
endif()
