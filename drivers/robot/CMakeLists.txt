# robot: the driver factory, the one place that opens "the robot" (simulator, session replay, camera;
# the ROS bridge plugs in here) for ffi-teach, ffi-repeat, the benchmark and the closed-loop tests.
ffi_library(robot SOURCES
  src/robot_factory.cpp)
target_link_libraries(ffi_robot PUBLIC ffi::drivers ffi::sim)
target_link_libraries(ffi_robot PRIVATE yaml-cpp)
