# drivers: sensor and base interfaces and their implementations (OpenCV camera, session replay, CARMEN
# replay; the simulator in sim/).
ffi_library(drivers SOURCES
  src/sensor_interfaces.cpp
  src/threaded_camera.cpp
  src/base_watchdog.cpp
  src/opencv_camera.cpp
  src/session_replay.cpp
  src/carmen_log.cpp)
target_link_libraries(ffi_drivers PUBLIC ffi::mapformat opencv_core opencv_imgcodecs opencv_videoio
                      )
add_subdirectory(sim)
add_subdirectory(robot)
if(FFI_HAVE_ROS)
  add_subdirectory(ros)
endif()
